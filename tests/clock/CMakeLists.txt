# SPDX-License-Identifier: Apache-2.0
robstride_add_test_binary(clock_tests LABEL threads
  SOURCES clock_test.cpp
  LIBS robstride::clock)
