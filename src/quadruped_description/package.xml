<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>quadruped_description</name>
  <version>0.2.0</version>
  <description>The thesis quadruped (Maufroy 2009, Table 4.2): URDF, leg kinematics (App. C.3), timing (App. E.1) and the topic conventions; pure Python.</description>
  <maintainer email="maintainers@quadruped-walk.invalid">quadruped-walk maintainers</maintainer>
  <license>Apache-2.0</license>


  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
