<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>tegotae_controller</name>
  <version>0.2.0</version>
  <description>Tegotae leg controller (Owaki et al. 2013, Owaki and Ishiguro 2017): d phi/dt = omega - sigma N cos phi, with the thesis leg controller's interfaces.</description>
  <maintainer email="maintainers@quadruped-walk.invalid">quadruped-walk maintainers</maintainer>
  <license>Apache-2.0</license>
  <exec_depend>leg_controller</exec_depend>
  <exec_depend>quadruped_description</exec_depend>
  <exec_depend>quadruped_runtime</exec_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
