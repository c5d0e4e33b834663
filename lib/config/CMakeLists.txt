# SPDX-License-Identifier: Apache-2.0
find_package(yaml-cpp REQUIRED)

# Configuration files: a strict YAML reader (file:line:column errors, unknown
# keys refused), the simulator's motor files, and the daemon's configuration,
# turned into the plain structs of lib/core and lib/sim.
add_library(robstride_config
  src/config_diff.cpp
  src/daemon_config.cpp
  src/sim_setup.cpp
  src/yaml_reader.cpp)
add_library(robstride::config ALIAS robstride_config)
target_include_directories(robstride_config PUBLIC include)
target_link_libraries(robstride_config PUBLIC robstride::core robstride::sim yaml-cpp PRIVATE fmt::fmt robstride_project_options)
