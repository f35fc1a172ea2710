<?xml version="1.0"?>
<!-- Hearth safe: 0.45 x 0.45 x 0.45 m. Frame: y up, +z front, origin at the bottom centre. -->
<robot name="safe">
  <link name="body">
      <collision name="back"><origin xyz="0 0.225 -0.205"/><geometry><box size="0.45 0.45 0.04"/></geometry></collision>
      <collision name="left"><origin xyz="-0.205 0.225 -0.025"/><geometry><box size="0.04 0.45 0.4"/></geometry></collision>
      <collision name="right"><origin xyz="0.205 0.225 -0.025"/><geometry><box size="0.04 0.45 0.4"/></geometry></collision>
      <collision name="bottom"><origin xyz="0 0.02 -0.005"/><geometry><box size="0.37 0.04 0.36"/></geometry></collision>
      <collision name="top"><origin xyz="0 0.43 -0.005"/><geometry><box size="0.37 0.04 0.36"/></geometry></collision>
  </link>
  <link name="door">
      <collision name="door"><origin xyz="0.225 0.225 -0.025"/><geometry><box size="0.45 0.45 0.05"/></geometry></collision>
  </link>
  <joint name="door_hinge" type="revolute">
    <parent link="body"/>
    <child link="door"/>
    <origin xyz="-0.225 0 0.225"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="1.75" effort="10" velocity="1"/>
  </joint>
</robot>
