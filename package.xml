<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>dbm</name>
  <version>0.1.0</version>
  <description>Dynamic Balance Matrices for multi-contact humanoid balance: contact stability, motion feasibility and whole-body control.</description>
  <maintainer email="dbm@example.org">dbm developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>cmake</buildtool_depend>
  <depend>eigen</depend>
  <depend>libqhull</depend>
  <depend>libcgal-dev</depend>
  <depend>urdfdom</depend>
  <test_depend>catch2</test_depend>
  <test_depend>benchmark</test_depend>

  <export>
    <build_type>cmake</build_type>
  </export>
</package>
