# SPDX-License-Identifier: Apache-2.0
# The project's version (CMake's project(VERSION)), for every program's --version.
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/robstride/version.hpp @ONLY)
add_library(robstride_version INTERFACE)
add_library(robstride::version ALIAS robstride_version)
target_include_directories(robstride_version INTERFACE ${CMAKE_CURRENT_BINARY_DIR}/include)
