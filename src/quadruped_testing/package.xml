<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>quadruped_testing</name>
  <version>0.2.0</version>
  <description>Launch-free pytest node tests: isolated rclpy contexts, ros2 run processes, a lock-step simulator harness.</description>
  <maintainer email="maintainers@quadruped-walk.invalid">quadruped-walk maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>quadruped_msgs</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>python3-pytest</exec_depend>
  <exec_depend>quadruped_description</exec_depend>
  <exec_depend>quadruped_runtime</exec_depend>
  <exec_depend>quadruped_sim</exec_depend>
  <exec_depend>quadruped_analysis</exec_depend>
  <exec_depend>nav_msgs</exec_depend>

  <exec_depend>quadruped_runners</exec_depend>
  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
