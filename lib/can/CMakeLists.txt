# SPDX-License-Identifier: Apache-2.0

# CAN transport: the Port interface, the SocketCAN backend, the bus lock, the
# in-process memory bus (the simulator's backend), and frames as text.
add_library(robstride_can
  src/bus_lock.cpp
  src/error_frame.cpp
  src/frame_bits.cpp
  src/frame_text.cpp
  src/interfaces.cpp
  src/memory_bus.cpp
  src/names.cpp
  src/open_port.cpp
  src/serial_framing.cpp
  src/serial_port.cpp
  src/socketcan_port.cpp)
robstride_sdk_library(robstride_can)
target_link_libraries(robstride_can PUBLIC robstride::protocol robstride::clock robstride::rt fmt::fmt PRIVATE $<BUILD_INTERFACE:robstride_project_options>)
# Tests may move the bus lock (ROBSTRIDE_TEST_LOCK_DIR) only for binaries run from this build tree.
# On the one file that reads it: a path in every file's flags makes ccache miss in another clone.
set_source_files_properties(src/bus_lock.cpp PROPERTIES COMPILE_DEFINITIONS ROBSTRIDE_BUILD_TREE="${CMAKE_BINARY_DIR}")
