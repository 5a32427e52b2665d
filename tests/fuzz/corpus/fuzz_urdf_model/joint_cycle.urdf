<?xml version="1.0"?>
<robot name="loop">
  <link name="base">
    <inertial><mass value="2"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>
  <link name="a">
    <inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="b">
    <inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <joint name="base_a" type="revolute">
    <parent link="base"/><child link="a"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" velocity="3" effort="10"/>
  </joint>
  <joint name="a_b" type="revolute">
    <parent link="a"/><child link="b"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" velocity="3" effort="10"/>
  </joint>
  <joint name="b_a" type="revolute">
    <parent link="b"/><child link="a"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" velocity="3" effort="10"/>
  </joint>
</robot>
