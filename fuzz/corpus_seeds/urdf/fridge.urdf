<?xml version="1.0"?>
<!-- Hearth fridge: 0.75 x 1.8 x 0.7 m. Frame: y up, +z front, origin at the bottom centre. -->
<robot name="fridge">
  <link name="body">
      <collision name="back"><origin xyz="0 0.9 -0.33"/><geometry><box size="0.75 1.8 0.04"/></geometry></collision>
      <collision name="left"><origin xyz="-0.355 0.9 -0.025"/><geometry><box size="0.04 1.8 0.65"/></geometry></collision>
      <collision name="right"><origin xyz="0.355 0.9 -0.025"/><geometry><box size="0.04 1.8 0.65"/></geometry></collision>
      <collision name="bottom"><origin xyz="0 0.02 -0.005"/><geometry><box size="0.67 0.04 0.61"/></geometry></collision>
      <collision name="top"><origin xyz="0 1.78 -0.005"/><geometry><box size="0.67 0.04 0.61"/></geometry></collision>
      <collision name="shelf0"><origin xyz="0 0.62 -0.01"/><geometry><box size="0.67 0.02 0.6"/></geometry></collision>
      <collision name="shelf1"><origin xyz="0 1.2 -0.01"/><geometry><box size="0.67 0.02 0.6"/></geometry></collision>
  </link>
  <link name="door">
      <collision name="door"><origin xyz="0.375 0.9 -0.025"/><geometry><box size="0.75 1.8 0.05"/></geometry></collision>
  </link>
  <joint name="door_hinge" type="revolute">
    <parent link="body"/>
    <child link="door"/>
    <origin xyz="-0.375 0 0.35"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="1.75" effort="10" velocity="1"/>
  </joint>
</robot>
