<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>quadruped_view</name>
  <version>0.2.0</version>
  <description>Seeing the robot: /tf records without tf2_msgs, and the live graph in the Foxglove app.</description>
  <maintainer email="maintainers@quadruped-walk.invalid">quadruped-walk maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>quadruped_description</exec_depend>
  <exec_depend>quadruped_runtime</exec_depend>
  <exec_depend>quadruped_recorder</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <!-- From PyPI, not from rosdep (requirements.txt pins them): pip install foxglove-sdk mcap-ros2-support -->
  <exec_depend>tf2_msgs</exec_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
