<?xml version="1.0"?>
<!--
  dockplan industrial 6-DOF arm: the geometry of a small industrial manipulator (offset shoulder,
  elbow offset, spherical wrist: axes z, y, y, x, y, x), mounted on the DS. A plausible design in
  dockplan's own numbers, not a product. Six joints for the five docking conditions of full mode:
  one degree of redundancy (the self-motion about the grasp axis line is used by s).
  Frames as the reference arm: ds_body is the DS frame, the arm on its +x side at x = 0.15 m.
  Acceleration limits: industrial_6dof.joint_limits.yaml beside this file.
-->
<robot name="industrial_6dof">
  <link name="ds_body"><collision><origin xyz="0 0 0"/><geometry><cylinder radius="0.15" length="2"/></geometry></collision></link>
  <link name="base_link"/>
  <link name="turret"><collision><origin xyz="0 0 0.05"/><geometry><cylinder radius="0.06" length="0.1"/></geometry></collision></link>
  <link name="upper_arm"><collision><origin xyz="0.2 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.05" length="0.34"/></geometry></collision></link>
  <link name="elbow"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="forearm"><collision><origin xyz="0.18 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.045" length="0.26"/></geometry></collision></link>
  <link name="wrist"/>
  <link name="flange"><collision><origin xyz="0.095 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.04" length="0.13"/></geometry></collision></link>
  <link name="tcp"/>
  <joint name="mount" type="fixed"><parent link="ds_body"/><child link="base_link"/><origin xyz="0.15 0 0"/></joint>
  <joint name="a1" type="revolute"><parent link="base_link"/><child link="turret"/><origin xyz="0 0 0"/><axis xyz="0 0 1"/><limit lower="-2.97" upper="2.97" velocity="0.9" effort="100"/></joint>
  <joint name="a2" type="revolute"><parent link="turret"/><child link="upper_arm"/><origin xyz="0.06 0 0.14"/><axis xyz="0 1 0"/><limit lower="-1.9" upper="1.9" velocity="0.8" effort="100"/></joint>
  <joint name="a3" type="revolute"><parent link="upper_arm"/><child link="elbow"/><origin xyz="0.4 0 0"/><axis xyz="0 1 0"/><limit lower="-2.6" upper="2.6" velocity="0.9" effort="100"/></joint>
  <joint name="a4" type="revolute"><parent link="elbow"/><child link="forearm"/><origin xyz="0 0 0.04"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" velocity="1.2" effort="100"/></joint>
  <joint name="a5" type="revolute"><parent link="forearm"/><child link="wrist"/><origin xyz="0.34 0 0"/><axis xyz="0 1 0"/><limit lower="-2.1" upper="2.1" velocity="1.2" effort="100"/></joint>
  <joint name="a6" type="revolute"><parent link="wrist"/><child link="flange"/><origin xyz="0 0 0"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" velocity="1.6" effort="100"/></joint>
  <joint name="tool" type="fixed"><parent link="flange"/><child link="tcp"/><origin xyz="0.16 0 0"/></joint>
</robot>
