# SPDX-License-Identifier: Apache-2.0
# Example clients of the DDS interface, built and tested with everything else.
find_package(CLI11 REQUIRED)

add_executable(print_state print_state.c)
target_link_libraries(print_state PRIVATE robstride::msgs)
target_compile_options(print_state PRIVATE -Wall -Wextra -Werror)

add_executable(sine_client sine_client.cpp)
target_link_libraries(sine_client PRIVATE robstride::client CLI11::CLI11 fmt::fmt robstride_project_options)
