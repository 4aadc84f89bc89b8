<?xml version="1.0"?>
<!--
  dockplan rail arm: a carriage on a vertical prismatic rail along the DS (+-0.5 m), then yaw,
  shoulder, elbow and wrist pitch, and a continuous wrist roll without <limit> position bounds.
  Six joints for full mode's five docking conditions. A plausible design in dockplan's own numbers,
  not a product. ds_body is the DS frame; the rail is mounted on its +x side at x = 0.15 m.
  Acceleration limits: rail_6dof.joint_limits.yaml beside this file.
-->
<robot name="rail_6dof">
  <link name="ds_body"><collision><origin xyz="0 0 0"/><geometry><cylinder radius="0.15" length="2"/></geometry></collision></link>
  <link name="base_link"/>
  <link name="carriage"><collision><origin xyz="0.025 0 0"/><geometry><box size="0.05 0.12 0.16"/></geometry></collision></link>
  <link name="turret"><collision><origin xyz="0 0 0"/><geometry><cylinder radius="0.045" length="0.08"/></geometry></collision></link>
  <link name="upper_arm"><collision><origin xyz="0.21 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.045" length="0.36"/></geometry></collision></link>
  <link name="forearm"><collision><origin xyz="0.19 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.04" length="0.32"/></geometry></collision></link>
  <link name="wrist"><collision><geometry><sphere radius="0.045"/></geometry></collision></link>
  <link name="gripper"><collision><origin xyz="0.1 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.04" length="0.1"/></geometry></collision></link>
  <link name="tcp"/>
  <joint name="mount" type="fixed"><parent link="ds_body"/><child link="base_link"/><origin xyz="0.15 0 0"/></joint>
  <joint name="rail" type="prismatic"><parent link="base_link"/><child link="carriage"/><origin xyz="0 0 0"/><axis xyz="0 0 1"/><limit lower="-0.5" upper="0.5" velocity="0.25" effort="100"/></joint>
  <joint name="yaw" type="revolute"><parent link="carriage"/><child link="turret"/><origin xyz="0.05 0 0"/><axis xyz="0 0 1"/><limit lower="-2.6" upper="2.6" velocity="0.8" effort="100"/></joint>
  <joint name="shoulder" type="revolute"><parent link="turret"/><child link="upper_arm"/><origin xyz="0.05 0 0"/><axis xyz="0 1 0"/><limit lower="-1.8" upper="1.8" velocity="0.7" effort="100"/></joint>
  <joint name="elbow" type="revolute"><parent link="upper_arm"/><child link="forearm"/><origin xyz="0.42 0 0"/><axis xyz="0 1 0"/><limit lower="-2.6" upper="2.6" velocity="0.8" effort="100"/></joint>
  <joint name="wrist_pitch" type="revolute"><parent link="forearm"/><child link="wrist"/><origin xyz="0.38 0 0"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" velocity="1" effort="100"/></joint>
  <joint name="wrist_roll" type="continuous"><parent link="wrist"/><child link="gripper"/><origin xyz="0 0 0"/><axis xyz="1 0 0"/><limit velocity="1.5" effort="100"/></joint>
  <joint name="tool" type="fixed"><parent link="gripper"/><child link="tcp"/><origin xyz="0.15 0 0"/></joint>
</robot>
