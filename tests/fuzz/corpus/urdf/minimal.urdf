<?xml version="1.0"?>
<robot name="minimal">
  <link name="ds_body"/>
  <link name="base_link"><collision><geometry><cylinder radius="0.05" length="0.1"/></geometry></collision></link>
  <link name="tcp"/>
  <joint name="mount" type="fixed"><parent link="ds_body"/><child link="base_link"/><origin xyz="0.15 0 0"/></joint>
  <joint name="slew" type="revolute"><parent link="base_link"/><child link="tcp"/><origin xyz="0.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
</robot>
