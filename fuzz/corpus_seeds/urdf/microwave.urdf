<?xml version="1.0"?>
<!-- Hearth microwave: 0.5 x 0.3 x 0.38 m. Frame: y up, +z front, origin at the bottom centre. -->
<robot name="microwave">
  <link name="body">
      <collision name="back"><origin xyz="0 0.15 -0.18"/><geometry><box size="0.5 0.3 0.02"/></geometry></collision>
      <collision name="left"><origin xyz="-0.24 0.15 -0.015"/><geometry><box size="0.02 0.3 0.35"/></geometry></collision>
      <collision name="right"><origin xyz="0.24 0.15 -0.015"/><geometry><box size="0.02 0.3 0.35"/></geometry></collision>
      <collision name="bottom"><origin xyz="0 0.01 -0.005"/><geometry><box size="0.46 0.02 0.33"/></geometry></collision>
      <collision name="top"><origin xyz="0 0.29 -0.005"/><geometry><box size="0.46 0.02 0.33"/></geometry></collision>
  </link>
  <link name="door">
      <collision name="door"><origin xyz="0.25 0.15 -0.015"/><geometry><box size="0.5 0.3 0.03"/></geometry></collision>
  </link>
  <joint name="door_hinge" type="revolute">
    <parent link="body"/>
    <child link="door"/>
    <origin xyz="-0.25 0 0.19"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="1.75" effort="10" velocity="1"/>
  </joint>
</robot>
