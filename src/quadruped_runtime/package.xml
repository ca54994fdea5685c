<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>quadruped_runtime</name>
  <version>0.2.0</version>
  <description>How the project nodes run: executor, main(), QoS profiles, declared parameter tables, stamps, and the lock-step protocol (pure).</description>
  <maintainer email="maintainers@quadruped-walk.invalid">quadruped-walk maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>quadruped_msgs</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>quadruped_description</exec_depend>
  <exec_depend>rosidl_parser</exec_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
