<?xml version="1.0"?>
<robot name="chain">
  <dbm_contact name="pad" frame="tip" vertices="0 0; 0.1 0; 0.1 0.1"/>
  <dbm_contact name="dot" frame="tip" vertices="0.01 0.02"/>
  <link name="root"><inertial><mass value="3"/><inertia ixx="0.3" ixy="0.01" ixz="0" iyy="0.3" iyz="0" izz="0.3"/></inertial></link>
  <link name="a"><inertial><origin xyz="0.1 0 0" rpy="0.1 0.2 0.3"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="b"><inertial><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="tip"/>
  <joint name="j1" type="continuous"><parent link="root"/><child link="a"/><axis xyz="0.3 0.4 0.866"/></joint>
  <joint name="j2" type="prismatic"><parent link="a"/><child link="b"/><origin xyz="0.2 0 0"/><axis xyz="1 0 0"/><limit lower="-0.1" upper="0.1" effort="100" velocity="1"/></joint>
  <joint name="j3" type="fixed"><parent link="b"/><child link="tip"/><origin xyz="0 0 0.05" rpy="0 1.5707963 0"/></joint>
</robot>
1