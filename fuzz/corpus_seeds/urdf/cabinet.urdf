<?xml version="1.0"?>
<!-- Hearth cabinet: 0.6 x 0.8 x 0.55 m. Frame: y up, +z front, origin at the bottom centre. -->
<robot name="cabinet">
  <link name="body">
      <collision name="back"><origin xyz="0 0.4 -0.265"/><geometry><box size="0.6 0.8 0.02"/></geometry></collision>
      <collision name="left"><origin xyz="-0.29 0.4 -0.015"/><geometry><box size="0.02 0.8 0.52"/></geometry></collision>
      <collision name="right"><origin xyz="0.29 0.4 -0.015"/><geometry><box size="0.02 0.8 0.52"/></geometry></collision>
      <collision name="bottom"><origin xyz="0 0.01 -0.005"/><geometry><box size="0.56 0.02 0.5"/></geometry></collision>
      <collision name="top"><origin xyz="0 0.79 -0.005"/><geometry><box size="0.56 0.02 0.5"/></geometry></collision>
      <collision name="shelf0"><origin xyz="0 0.4 -0.01"/><geometry><box size="0.56 0.02 0.49"/></geometry></collision>
  </link>
  <link name="door">
      <collision name="door"><origin xyz="0.3 0.4 -0.015"/><geometry><box size="0.6 0.8 0.03"/></geometry></collision>
  </link>
  <joint name="door_hinge" type="revolute">
    <parent link="body"/>
    <child link="door"/>
    <origin xyz="-0.3 0 0.275"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="1.75" effort="10" velocity="1"/>
  </joint>
</robot>
