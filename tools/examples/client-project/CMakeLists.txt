# SPDX-License-Identifier: Apache-2.0
# A program of your own against robstrided's C++ client library, built outside this tree from the
# installed SDK (docs/client-library.md):
#   cmake --install BUILD --component dev            (as root; or DESTDIR=... for a staging root)
#   cmake -S tools/examples/client-project -B /tmp/report && cmake --build /tmp/report
cmake_minimum_required(VERSION 3.25)
project(motor_report LANGUAGES C CXX)

find_package(robstride_client 0.1 REQUIRED)

add_executable(motor_report motor_report.cpp)
target_compile_features(motor_report PRIVATE cxx_std_20)
target_link_libraries(motor_report PRIVATE robstride::client)
