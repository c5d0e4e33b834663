# SPDX-License-Identifier: Apache-2.0
# The DDS interface: idlc generates the C types and topic descriptors; they are
# built once into robstride_msgs, which every DDS user links.
find_package(CycloneDDS REQUIRED)

idlc_generate(TARGET robstride_msgs_generated FILES robstride_msgs.idl)

add_library(robstride_msgs STATIC)
target_link_libraries(robstride_msgs PRIVATE robstride_msgs_generated PUBLIC CycloneDDS::ddsc)
target_include_directories(robstride_msgs SYSTEM PUBLIC
  $<TARGET_PROPERTY:robstride_msgs_generated,INTERFACE_INCLUDE_DIRECTORIES>)
add_library(robstride::msgs ALIAS robstride_msgs)
