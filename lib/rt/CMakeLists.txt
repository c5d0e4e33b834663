# SPDX-License-Identifier: Apache-2.0
# What the threads share, in every layer: the wait-free hand-offs (SPSC queues over Debian's
# ReaderWriterQueue, the triple buffer), the eventfd wake-up, the rate limiter and thread names.
# Nothing here allocates or blocks after construction.
add_library(robstride_rt src/wake_signal.cpp)
robstride_sdk_library(robstride_rt)
target_link_libraries(robstride_rt PRIVATE $<BUILD_INTERFACE:robstride_project_options>)
