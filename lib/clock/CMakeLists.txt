# SPDX-License-Identifier: Apache-2.0
# The time source (real or manual), shared by the CAN layer, the simulator, the control core
# and the DDS adapter.
add_library(robstride_clock INTERFACE)
robstride_sdk_library(robstride_clock)
