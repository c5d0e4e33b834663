# SPDX-License-Identifier: Apache-2.0
find_package(CLI11 REQUIRED)

add_executable(robstride-sim main.cpp)
target_link_libraries(robstride-sim PRIVATE robstride::version robstride::cli_docs robstride::config robstride::can CLI11::CLI11 fmt::fmt
  robstride_project_options)
