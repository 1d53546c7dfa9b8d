<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<!-- Cairn's message definitions as a ROS 2 interface package (build it in a ROS 2 workspace;
     Cairn itself does not use ROS). See ../../README.md. -->
<package format="3">
  <name>cairn</name>
  <version>0.1.0</version>
  <description>Message types of the Cairn SLAM backend's DDS topics (rt/cairn/...)</description>
  <maintainer email="cairn@example.org">Cairn developers</maintainer>
  <license>TBD</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <depend>builtin_interfaces</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
