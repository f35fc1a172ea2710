<?xml version="1.0"?>
<!-- Hearth drawer: 0.5 x 0.18 x 0.5 m. Frame: y up, +z front, origin at the bottom centre. -->
<robot name="drawer">
  <link name="body">
      <collision name="back"><origin xyz="0 0.09 -0.2425"/><geometry><box size="0.5 0.18 0.015"/></geometry></collision>
      <collision name="left"><origin xyz="-0.2425 0.09 0"/><geometry><box size="0.015 0.18 0.5"/></geometry></collision>
      <collision name="right"><origin xyz="0.2425 0.09 0"/><geometry><box size="0.015 0.18 0.5"/></geometry></collision>
      <collision name="top"><origin xyz="0 0.1725 0.0075"/><geometry><box size="0.47 0.015 0.485"/></geometry></collision>
  </link>
  <link name="tray">
      <collision name="front"><origin xyz="0 0.0825 0.24"/><geometry><box size="0.46 0.155 0.02"/></geometry></collision>
      <collision name="bottom"><origin xyz="0 0.0125 0.0025"/><geometry><box size="0.46 0.015 0.455"/></geometry></collision>
      <collision name="tray_back"><origin xyz="0 0.064 -0.22"/><geometry><box size="0.46 0.088 0.01"/></geometry></collision>
  </link>
  <joint name="slide" type="prismatic">
    <parent link="body"/>
    <child link="tray"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.35" effort="10" velocity="1"/>
  </joint>
</robot>
