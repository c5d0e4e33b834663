# SPDX-License-Identifier: Apache-2.0
# Recordings of the daemon's topics as MCAP (robstridectl record --format mcap, robstride-web's
# recorder): each sample's CDR as it came over the wire, with the ros2msg schemas of the shipped
# .msg files, so Foxglove and ros2 bag read the files as ROS 2 recordings.

# The schemas: each shipped .msg with the ones it uses after it, as the ros2msg encoding wants
# them, compiled in (reconfigured when a .msg changes).
set(msg_dir ${PROJECT_SOURCE_DIR}/idl/ros2/robstride_msgs/msg)
function(ros2_definition out top)
  file(READ ${msg_dir}/${top}.msg definition)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${msg_dir}/${top}.msg)
  foreach(used ${ARGN})
    file(READ ${msg_dir}/${used}.msg used_definition)
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${msg_dir}/${used}.msg)
    string(REPEAT "=" 80 divider)
    string(APPEND definition "${divider}\nMSG: robstride_msgs/${used}\n${used_definition}")
  endforeach()
  set(${out} "${definition}" PARENT_SCOPE)
endfunction()
ros2_definition(BUS_STATE_DEFINITION BusState MotorState)
ros2_definition(EVENT_DEFINITION Event)
ros2_definition(BUS_DIAGNOSTICS_DEFINITION BusDiagnostics MotorDiagnostics)
ros2_definition(PARAMETERS_DEFINITION Parameters MotorParameters ParameterValue)
configure_file(src/ros2_schemas.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/ros2_schemas.cpp @ONLY)

add_library(robstride_recording
  src/mcap_recorder.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/ros2_schemas.cpp)
add_library(robstride::recording ALIAS robstride_recording)
target_include_directories(robstride_recording PUBLIC include)
target_link_libraries(robstride_recording PUBLIC robstride::client robstride::mcap
  PRIVATE fmt::fmt robstride::version robstride_project_options)
