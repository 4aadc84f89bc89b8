<?xml version="1.0"?>
<!--
  dockplan redundant 7-DOF arm: shoulder (z, y, x), elbow (y, x), wrist (y, x), an S-R-S layout
  whose docking poses form continuous families (seven joints, five docking conditions in full
  mode). A plausible design in dockplan's own numbers, not a product. Mounted as the reference
  arm: ds_body is the DS frame, the arm on its +x side at x = 0.15 m.
  Acceleration limits: redundant_7dof.joint_limits.yaml beside this file.
-->
<robot name="redundant_7dof">
  <link name="ds_body"><collision><origin xyz="0 0 0"/><geometry><cylinder radius="0.15" length="2"/></geometry></collision></link>
  <link name="base_link"/>
  <link name="shoulder"><collision><origin xyz="0 0 0.04"/><geometry><cylinder radius="0.06" length="0.08"/></geometry></collision></link>
  <link name="upper_arm_root"/>
  <link name="upper_arm"><collision><origin xyz="0.2 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.05" length="0.32"/></geometry></collision></link>
  <link name="forearm_root"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="forearm"><collision><origin xyz="0.18 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.045" length="0.28"/></geometry></collision></link>
  <link name="wrist"/>
  <link name="flange"><collision><origin xyz="0.09 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.04" length="0.12"/></geometry></collision></link>
  <link name="tcp"/>
  <joint name="mount" type="fixed"><parent link="ds_body"/><child link="base_link"/><origin xyz="0.15 0 0"/></joint>
  <joint name="s1" type="revolute"><parent link="base_link"/><child link="shoulder"/><origin xyz="0 0 0"/><axis xyz="0 0 1"/><limit lower="-2.9" upper="2.9" velocity="0.9" effort="100"/></joint>
  <joint name="s2" type="revolute"><parent link="shoulder"/><child link="upper_arm_root"/><origin xyz="0 0 0.12"/><axis xyz="0 1 0"/><limit lower="-1.9" upper="1.9" velocity="0.8" effort="100"/></joint>
  <joint name="s3" type="revolute"><parent link="upper_arm_root"/><child link="upper_arm"/><origin xyz="0 0 0"/><axis xyz="1 0 0"/><limit lower="-2.9" upper="2.9" velocity="1" effort="100"/></joint>
  <joint name="e1" type="revolute"><parent link="upper_arm"/><child link="forearm_root"/><origin xyz="0.4 0 0"/><axis xyz="0 1 0"/><limit lower="-2.5" upper="2.5" velocity="0.9" effort="100"/></joint>
  <joint name="e2" type="revolute"><parent link="forearm_root"/><child link="forearm"/><origin xyz="0 0 0"/><axis xyz="1 0 0"/><limit lower="-2.9" upper="2.9" velocity="1.2" effort="100"/></joint>
  <joint name="w1" type="revolute"><parent link="forearm"/><child link="wrist"/><origin xyz="0.36 0 0"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" velocity="1.2" effort="100"/></joint>
  <joint name="w2" type="revolute"><parent link="wrist"/><child link="flange"/><origin xyz="0 0 0"/><axis xyz="1 0 0"/><limit lower="-2.9" upper="2.9" velocity="1.6" effort="100"/></joint>
  <joint name="tool" type="fixed"><parent link="flange"/><child link="tcp"/><origin xyz="0.15 0 0"/></joint>
</robot>
