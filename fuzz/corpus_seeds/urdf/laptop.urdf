<?xml version="1.0"?>
<!-- Hearth laptop: 0.34 x 0.02 x 0.24 m. Frame: y up, +z front, origin at the bottom centre. -->
<robot name="laptop">
  <link name="body">
      <collision name="bottom"><origin xyz="0 0.006 0"/><geometry><box size="0.34 0.012 0.24"/></geometry></collision>
  </link>
  <link name="lid">
      <collision name="lid"><origin xyz="0 -0.004 0.12"/><geometry><box size="0.34 0.008 0.24"/></geometry></collision>
  </link>
  <joint name="hinge" type="revolute">
    <parent link="body"/>
    <child link="lid"/>
    <origin xyz="0 0.02 -0.12"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="1.92" effort="10" velocity="1"/>
  </joint>
</robot>
