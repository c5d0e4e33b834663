# SPDX-License-Identifier: Apache-2.0
# The DDS interface: idlc generates the C types and topic descriptors; they are
# built once into robstride_msgs, which every DDS user links.
find_package(CycloneDDS REQUIRED)

idlc_generate(TARGET robstride_msgs_generated FILES robstride_msgs.idl)

add_library(robstride_msgs STATIC)
target_link_libraries(robstride_msgs PRIVATE $<BUILD_INTERFACE:robstride_msgs_generated> PUBLIC CycloneDDS::ddsc)
target_include_directories(robstride_msgs SYSTEM PUBLIC
  $<BUILD_INTERFACE:$<TARGET_PROPERTY:robstride_msgs_generated,INTERFACE_INCLUDE_DIRECTORIES>>)
robstride_sdk_library(robstride_msgs)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/robstride_msgs.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  COMPONENT dev EXCLUDE_FROM_ALL)
