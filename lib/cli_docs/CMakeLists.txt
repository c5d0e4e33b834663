# SPDX-License-Identifier: Apache-2.0
# Man pages and shell completion generated from a program's CLI11 definition, so that neither is
# written twice (robstridectl, robstrided and robstride-sim print theirs; the build installs them).
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
add_library(robstride_cli_docs STATIC src/man_page.cpp src/bash_completion.cpp)
add_library(robstride::cli_docs ALIAS robstride_cli_docs)
target_include_directories(robstride_cli_docs PUBLIC include)
target_link_libraries(robstride_cli_docs PUBLIC CLI11::CLI11 PRIVATE fmt::fmt robstride_project_options)
