<?xml version="1.0"?>
<robot name="mixed">
  <link name="base"><inertial><origin xyz="0.01 -0.02 0.05" rpy="0.1 0.2 0.3"/><mass value="6"/>
    <inertia ixx="0.3" ixy="0.01" ixz="-0.02" iyy="0.25" iyz="0.03" izz="0.2"/></inertial></link>
  <link name="upper"><inertial><origin xyz="0 0.05 -0.2" rpy="0.4 0 -0.3"/><mass value="4"/>
    <inertia ixx="0.08" ixy="0" ixz="0.004" iyy="0.07" iyz="0" izz="0.02"/></inertial></link>
  <link name="slider"><inertial><origin xyz="0.1 0 0"/><mass value="2.5"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial></link>
  <link name="bracket"><inertial><origin xyz="0 0 0.03" rpy="0 0.5 0"/><mass value="1.5"/>
    <inertia ixx="0.003" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.005"/></inertial></link>
  <link name="wrist"><inertial><origin xyz="0.02 0.01 -0.04"/><mass value="1"/>
    <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.001"/></inertial></link>
  <link name="tool_tip"/>
  <link name="leg"><inertial><origin xyz="0 0 -0.25"/><mass value="5"/>
    <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.01"/></inertial></link>
  <link name="sole"/>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
    <origin xyz="0.1 0.2 0.3" rpy="0.3 -0.2 0.7"/><axis xyz="0.3 -0.5 0.8"/>
    <limit lower="-2" upper="2" effort="100" velocity="5"/></joint>
  <joint name="extend" type="prismatic"><parent link="upper"/><child link="slider"/>
    <origin xyz="0 0 -0.4" rpy="0 0.4 0"/><axis xyz="1 1 0"/>
    <limit lower="-0.2" upper="0.3" effort="500" velocity="1"/></joint>
  <joint name="bracket_mount" type="fixed"><parent link="slider"/><child link="bracket"/>
    <origin xyz="0.2 0 0.05" rpy="1.0 0.2 -0.4"/></joint>
  <joint name="twist" type="continuous"><parent link="bracket"/><child link="wrist"/>
    <origin xyz="0 0.05 0.1"/><axis xyz="0 0 -1"/></joint>
  <joint name="tip_mount" type="fixed"><parent link="wrist"/><child link="tool_tip"/>
    <origin xyz="0.05 0 -0.1" rpy="0 0 1.2"/></joint>
  <joint name="hip" type="revolute"><parent link="base"/><child link="leg"/>
    <origin xyz="0 -0.1 -0.1"/><axis xyz="1 0 0"/><limit lower="-1.5" upper="1.5" effort="100" velocity="5"/></joint>
  <joint name="sole_mount" type="fixed"><parent link="leg"/><child link="sole"/>
    <origin xyz="0.05 0 -0.5" rpy="0 -0.1 0"/></joint>
</robot>