<?xml version="1.0"?>
<robot name="two">
  <link name="base">
    <inertial><origin xyz="0 0 0.1"/><mass value="nan"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>
  <link name="arm">
    <inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="sole"/>
  <joint name="knee" type="revolute">
    <parent link="base"/><child link="arm"/><origin xyz="0 0 0.5"/><axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="1.5" velocity="3" effort="10"/>
  </joint>
  <joint name="sole_mount" type="fixed">
    <parent link="arm"/><child link="sole"/><origin xyz="0.3 0 0"/>
  </joint>
</robot>
