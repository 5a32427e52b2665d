<?xml version="1.0"?>
<robot name="ring">
  <link name="a"/>
  <link name="b"/>
  <joint name="a_b" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="b_a" type="fixed"><parent link="b"/><child link="a"/></joint>
</robot>
