<?xml version="1.0"?>
<robot name="chain">
  <link name="wam_base">
    <inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="link1">
    <inertial><origin xyz="0 0 0.1"/><mass value="0.5"/><inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.001"/></inertial>
    <collision><origin xyz="0 0 0.1"/><geometry><cylinder radius="0.03" length="0.2"/></geometry></collision>
  </link>
  <link name="bh_palm">
    <collision><geometry><box size="0.08 0.08 0.02"/></geometry></collision>
  </link>
  <joint name="j1" type="revolute">
    <parent link="wam_base"/><child link="link1"/><origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-2.6" upper="2.6" effort="10" velocity="2"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="link1"/><child link="bh_palm"/><origin xyz="0 0 0.2" rpy="1.5708 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-1.5" upper="1.5" effort="10" velocity="2"/><mimic joint="j1" multiplier="0.5"/>
  </joint>
</robot>
