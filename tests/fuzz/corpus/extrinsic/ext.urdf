<?xml version="1.0"?>
<robot name="r">
  <link name="camera"/>
  <link name="lidar"/>
  <joint name="camera_to_lidar" type="fixed">
    <parent link="camera"/>
    <child link="lidar"/>
    <origin xyz="0.03 -0.12 -0.05" rpy="-1.5708 0 -1.5708"/>
  </joint>
</robot>
