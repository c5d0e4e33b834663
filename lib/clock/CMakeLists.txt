# SPDX-License-Identifier: Apache-2.0
# The time source (real or manual), shared by the CAN layer, the simulator, the control core
# and the DDS adapter.
add_library(robstride_clock INTERFACE)
add_library(robstride::clock ALIAS robstride_clock)
target_include_directories(robstride_clock INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
robstride_sdk_library(robstride_clock)
