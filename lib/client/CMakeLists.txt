# SPDX-License-Identifier: Apache-2.0
# The C++ client of the daemon's DDS interface: its samples as typed views and their JSON forms,
# admin requests and their replies, setpoints. robstridectl, robstride-web and sine_client use it;
# so may a user's program (cmake/ClientSdk.cmake, docs/client-library.md). Prints nothing.
find_package(nlohmann_json REQUIRED)

add_library(robstride_client
  src/daemon_client.cpp
  src/json.cpp
  src/views.cpp
  src/warning_log.cpp)
robstride_sdk_library(robstride_client)
target_link_libraries(robstride_client PUBLIC robstride::dds robstride::security robstride::core robstride::protocol
    nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt $<BUILD_INTERFACE:robstride_project_options>)

robstride_install_sdk()
