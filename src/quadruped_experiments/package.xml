<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>quadruped_experiments</name>
  <version>0.2.0</version>
  <description>The thesis's Chapter 4-5 experiments (figures and tables), ours beside the thesis's.</description>
  <maintainer email="maintainers@quadruped-walk.invalid">quadruped-walk maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>quadruped_description</exec_depend>
  <exec_depend>quadruped_analysis</exec_depend>
  <exec_depend>quadruped_runners</exec_depend>
  <exec_depend>perturbation</exec_depend>
  <exec_depend>coordination</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>leg_controller</exec_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
