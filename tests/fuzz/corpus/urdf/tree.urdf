<robot name="tree">
  <link name="torso"><inertial><mass value="5"/><inertia ixx="0.5" ixy="0" ixz="0" iyy="0.5" iyz="0" izz="0.5"/></inertial></link>
  <link name="l"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="r"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="jl" type="revolute"><parent link="torso"/><child link="l"/><origin xyz="0 0.2 0"/><axis xyz="1 0 0"/><limit lower="-2" upper="2" effort="50" velocity="3"/></joint>
  <joint name="jr" type="revolute"><parent link="torso"/><child link="r"/><origin xyz="0 -0.2 0"/><axis xyz="1 0 0"/><limit lower="-2" upper="2" effort="50" velocity="3"/></joint>
</robot>
1