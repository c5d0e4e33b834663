# SPDX-License-Identifier: Apache-2.0
# A ROS 2 interface package mirroring idl/robstride_msgs.idl; build it in a
# ROS 2 workspace (colcon build --packages-select robstride_msgs). robstrided's
# own build does not use it; tests/idl checks that it matches the IDL.
cmake_minimum_required(VERSION 3.8)
project(robstride_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  msg/BusDiagnostics.msg
  msg/BusState.msg
  msg/Command.msg
  msg/Event.msg
  msg/FoundMotor.msg
  msg/MotorDiagnostics.msg
  msg/MotorParameters.msg
  msg/MotorSetpoint.msg
  msg/MotorState.msg
  msg/Parameters.msg
  msg/ParameterValue.msg
  msg/Reply.msg
  msg/Request.msg)

ament_package()
