# SPDX-License-Identifier: Apache-2.0
cmake_minimum_required(VERSION 3.25)
project(robstrided VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# Release by default: debug information was a third of the compile time of
# every build scripts/test makes. The sanitizer builds are Debug (-g).
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -O2, not CMake's -O3: no measurable gain here, and g++ 12 then reports a false
# -Wstringop-overflow inside fmt's headers.
string(REPLACE "-O3" "-O2" CMAKE_CXX_FLAGS_RELEASE "${CMAKE_CXX_FLAGS_RELEASE}")
string(REPLACE "-O3" "-O2" CMAKE_C_FLAGS_RELEASE "${CMAKE_C_FLAGS_RELEASE}")

set(ROBSTRIDE_SANITIZE "" CACHE STRING "Sanitizer build: '' (none), 'address' (address+undefined) or 'thread'")
set_property(CACHE ROBSTRIDE_SANITIZE PROPERTY STRINGS "" address thread)
option(ROBSTRIDE_FUZZ "Build only the libFuzzer targets (needs clang)" OFF)
set(ROBSTRIDE_WEB AUTO CACHE STRING
  "robstride-web: AUTO (built when Boost >= 1.74 and npm are found), ON (both required) or OFF")
set_property(CACHE ROBSTRIDE_WEB PROPERTY STRINGS AUTO ON OFF)
if(NOT ROBSTRIDE_WEB MATCHES "^(AUTO|ON|OFF)$")
  message(FATAL_ERROR "ROBSTRIDE_WEB is '${ROBSTRIDE_WEB}'; give AUTO, ON or OFF")
endif()
option(ROBSTRIDE_BENCH "Build the benchmarks too (scripts/bench; needs libbenchmark-dev)" OFF)

include(cmake/Ccache.cmake)
include(cmake/Hardening.cmake)
include(cmake/ProjectOptions.cmake)
include(cmake/ClientSdk.cmake)

find_package(fmt REQUIRED)

if(ROBSTRIDE_FUZZ)
  # The libraries and the fuzz targets; no tools, daemon or tests.
  add_subdirectory(idl)
  add_subdirectory(lib)
  add_subdirectory(tests/fuzz)
  return()
endif()

add_subdirectory(idl)
add_subdirectory(lib)

add_subdirectory(daemon)
add_subdirectory(tools)

include(cmake/Install.cmake)

if(ROBSTRIDE_BENCH)
  add_subdirectory(bench)
endif()

enable_testing()
add_subdirectory(tests)
