<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>heed_interfaces</name>
  <version>1.0.0</version>
  <description>
    The ROS 2 interfaces a robot serves for Heed, the teaching station for
    robot learning from demonstration: the action ExecuteTask (carry out an
    approved task script step by step) and the service CheckTask (its dry
    run). Heed reaches them through rosbridge_server (docs/robot-link.md).
  </description>
  <maintainer email="heed@example.org">Heed maintainers</maintainer>
  <license>Same licence as Heed</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>

  <depend>action_msgs</depend>

  <exec_depend>rosidl_default_runtime</exec_depend>

  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
