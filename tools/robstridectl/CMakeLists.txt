# SPDX-License-Identifier: Apache-2.0
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

# Everything but main(), so the tests drive the same code the tool runs.
add_library(robstridectl_commands STATIC
  bringup_commands.cpp
  bus_check_command.cpp
  calibrate_command.cpp
  busload_command.cpp
  command_line.cpp
  command_suggestion.cpp
  daemon_commands.cpp
  decode_command.cpp
  compat_commands.cpp
  direct_link.cpp
  direct_ops.cpp
  direct_requester.cpp
  direct_telemetry.cpp
  message_json.cpp
  motor_table.cpp
  record_mcap.cpp
  security_commands.cpp
  stop_signals.cpp
  telemetry_commands.cpp)
target_include_directories(robstridectl_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(robstridectl_commands
  PUBLIC robstride::client robstride::protocol robstride::can robstride::core robstride::dds robstride::security
    nlohmann_json::nlohmann_json
    CLI11::CLI11
  PRIVATE robstride::param_backup robstride::recording fmt::fmt robstride::version robstride::cli_docs robstride_project_options)

add_executable(robstridectl main.cpp)
target_link_libraries(robstridectl PRIVATE robstridectl_commands robstride::version CLI11::CLI11 fmt::fmt robstride_project_options)
