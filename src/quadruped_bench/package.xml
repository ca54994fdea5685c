<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>quadruped_bench</name>
  <version>0.2.0</version>
  <description>The benchmark: real-time factors of the graph and its limits side by side, the free-running pace against fixed R, DDS transport (quadruped bench).</description>
  <maintainer email="maintainers@quadruped-walk.invalid">quadruped-walk maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>quadruped_description</exec_depend>
  <exec_depend>quadruped_runtime</exec_depend>
  <exec_depend>quadruped_sim</exec_depend>
  <exec_depend>quadruped_runners</exec_depend>
  <exec_depend>quadruped_recorder</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>quadruped_msgs</exec_depend>
  <exec_depend>quadruped_analysis</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
