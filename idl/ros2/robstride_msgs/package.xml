<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>robstride_msgs</name>
  <version>0.1.0</version>
  <description>
    The message types of robstrided's DDS topics (state, command, request, reply, parameters,
    diagnostics, events). Built in a ROS 2 workspace, it lets ROS 2 nodes read and write the
    daemon's topics natively: ros2 topic echo /robstride/state.
  </description>
  <maintainer email="maintainers@robstrided.invalid">robstrided maintainers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
