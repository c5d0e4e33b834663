# SPDX-License-Identifier: Apache-2.0
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)

# Everything but main(), so the tests drive the same code the daemon runs.
add_library(robstrided_service STATIC buses.cpp bus_monitor.cpp flap_watch.cpp command_line.cpp config_reload.cpp fleet_status.cpp
  logging.cpp service_notifier.cpp service_supervisor.cpp startup.cpp)
target_include_directories(robstrided_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(robstrided_service
  PUBLIC robstride::config robstride::core robstride::dds robstride::sim robstride::can robstride::security
    robstride::cli_docs robstride::version CLI11::CLI11 spdlog::spdlog fmt::fmt
  PRIVATE PkgConfig::SYSTEMD robstride_project_options)

# What main.cpp links: the daemon, and tests/daemon's build of it with fault injection.
add_library(robstrided_main_deps INTERFACE)
target_link_libraries(robstrided_main_deps INTERFACE robstrided_service robstride::version robstride::cli_docs
  robstride::config robstride::core robstride::sim robstride::can robstride::dds robstride::security CLI11::CLI11
  spdlog::spdlog fmt::fmt robstride_project_options)

add_executable(robstrided main.cpp)
target_link_libraries(robstrided PRIVATE robstrided_main_deps)
