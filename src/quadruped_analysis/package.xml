<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>quadruped_analysis</name>
  <version>0.2.0</version>
  <description>What a trial is and what it measured (no rclpy): the trial specification and its --set grammar, the registered leg controllers, the time series of a trial, the gait metrics, the survival judgement of Sec 5.2.3, the summary.</description>
  <maintainer email="maintainers@quadruped-walk.invalid">quadruped-walk maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>quadruped_description</exec_depend>
  <exec_depend>quadruped_runtime</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
