<?xml version="1.0"?>
<!-- Hearth box: 0.35 x 0.25 x 0.3 m. Frame: y up, +z front, origin at the bottom centre. -->
<robot name="box">
  <link name="body">
      <collision name="bottom"><origin xyz="0 0.0075 0"/><geometry><box size="0.35 0.015 0.3"/></geometry></collision>
      <collision name="back"><origin xyz="0 0.125 -0.1425"/><geometry><box size="0.35 0.22 0.015"/></geometry></collision>
      <collision name="front"><origin xyz="0 0.125 0.1425"/><geometry><box size="0.35 0.22 0.015"/></geometry></collision>
      <collision name="left"><origin xyz="-0.1675 0.125 0"/><geometry><box size="0.015 0.22 0.27"/></geometry></collision>
      <collision name="right"><origin xyz="0.1675 0.125 0"/><geometry><box size="0.015 0.22 0.27"/></geometry></collision>
  </link>
  <link name="lid">
      <collision name="lid"><origin xyz="0 -0.0075 0.15"/><geometry><box size="0.35 0.015 0.3"/></geometry></collision>
  </link>
  <joint name="hinge" type="revolute">
    <parent link="body"/>
    <child link="lid"/>
    <origin xyz="0 0.25 -0.15"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="1.75" effort="10" velocity="1"/>
  </joint>
</robot>
