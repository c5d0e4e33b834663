# SPDX-License-Identifier: Apache-2.0
find_package(yaml-cpp REQUIRED)

# A motor's parameters as a backup file and back (the YAML of `robstridectl param dump`), over any
# Requester: robstridectl and robstride-web's dashboard write and read the same files.
add_library(robstride_param_backup
  src/dump.cpp
  src/load.cpp)
add_library(robstride::param_backup ALIAS robstride_param_backup)
target_include_directories(robstride_param_backup PUBLIC include)
target_link_libraries(robstride_param_backup PUBLIC robstride::client robstride::protocol
  PRIVATE yaml-cpp fmt::fmt robstride::version robstride_project_options)
