<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<!-- pilesafe's DDS types as a ROS 2 message package: the .msg twins of the IDL in this folder
     (docs/interfaces.md, "ROS 2"). Building it with colcon is untested: Debian 12 has no ROS 2. -->
<package format="3">
  <name>pilesafe_msgs</name>
  <version>0.1.0</version>
  <description>Messages of pilesafe: detected, refined objects, support graphs, candidates, cell events, health</description>
  <maintainer email="pilesafe@localhost">pilesafe maintainers</maintainer>
  <license>Proprietary</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>

  <depend>builtin_interfaces</depend>
  <depend>geometry_msgs</depend>
  <depend>std_msgs</depend>

  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
