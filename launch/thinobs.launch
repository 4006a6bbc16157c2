<!-- thinobs_ros, the thin-obstacle detector, on a stereo camera (docs/ROS.md).
     roslaunch thinobs thinobs.launch [calibration:=CAMCHAIN.yaml] [config:=thinobs.yaml] [left:=... right:=...] -->
<launch>
  <arg name="calibration" default="" doc="a Kalibr camchain, an OpenCV stereo file or a EuRoC mav0/ folder; empty: the cameras' camera_info (and their mountings from tf)"/>
  <arg name="config" default="" doc="the configuration file of thinobs run (thinobs config prints every key); empty: the defaults"/>
  <arg name="mode" default="stereo" doc="stereo, or mono (cam0 and odometry)"/>
  <arg name="backend" default="simd" doc="simd, opencl or ref"/>
  <arg name="device" default="" doc="the OpenCL device for backend opencl (thinobs devices lists them)"/>
  <arg name="left" default="/cam0/image_raw"/>
  <arg name="right" default="/cam1/image_raw"/>
  <arg name="imu" default="/imu0"/>
  <arg name="odom" default="/odom0"/>
  <arg name="sonar" default="/sonar0" doc="the sensor_msgs/Range topic of the sonar ring"/>
  <arg name="sonar_frames" default="" doc="the sonars' frames in ring order, comma-separated; empty: no sonar"/>
  <arg name="body_frame" default="body" doc="the frame the sonars' poses are looked up in"/>
  <arg name="approximate_sync" default="false" doc="pair images whose stamps differ (cameras without a common trigger)"/>
  <arg name="output" default="screen"/>

  <node name="thinobs" pkg="thinobs" type="thinobs_ros" output="$(arg output)" required="true">
    <param name="calibration" value="$(arg calibration)"/>
    <param name="config" value="$(arg config)"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="backend" value="$(arg backend)"/>
    <param name="device" value="$(arg device)"/>
    <param name="sonar_frames" value="$(arg sonar_frames)"/>
    <param name="sonar_topics" value="$(arg sonar)"/>
    <param name="body_frame" value="$(arg body_frame)"/>
    <param name="approximate_sync" value="$(arg approximate_sync)"/>
    <remap from="cam0/image_raw" to="$(arg left)"/>
    <remap from="cam1/image_raw" to="$(arg right)"/>
    <remap from="imu0" to="$(arg imu)"/>
    <remap from="odom0" to="$(arg odom)"/>
  </node>
</launch>
