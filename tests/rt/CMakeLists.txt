# SPDX-License-Identifier: Apache-2.0
robstride_add_test_binary(rt_tests LABEL threads
  SOURCES rate_limiter_test.cpp spsc_queue_test.cpp thread_name_test.cpp triple_buffer_test.cpp
  LIBS robstride::rt)
