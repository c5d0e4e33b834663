# SPDX-License-Identifier: Apache-2.0

# The RobStride codec: values to frames and back. Pure: no I/O, and no
# allocation on encode or decode (describe() and version_string() build text).
add_library(robstride_protocol
  src/codec.cpp
  src/describe.cpp
  src/faults.cpp
  src/identifier.cpp
  src/mit_bridge.cpp
  src/mit_codec.cpp
  src/mit_describe.cpp
  src/models.cpp
  src/names.cpp
  src/parameters.cpp
  src/scaling.cpp)
robstride_sdk_library(robstride_protocol)
target_link_libraries(robstride_protocol PUBLIC fmt::fmt PRIVATE $<BUILD_INTERFACE:robstride_project_options>)
