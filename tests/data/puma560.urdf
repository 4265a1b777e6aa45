<?xml version="1.0"?>
<!--
  The PUMA-560 of tests/data/puma560_joints.toml written as URDF: a test fixture for codegen/urdf_import.py
  (tests/urdf_import.rs imports it with tests/data/urdf/puma560_side.toml and compares the result with
  the joints file). Joint k's origin, axis and limits are the joints file's link k; each link's inertial
  is the joints file's, except that
  - a fixed joint `base_mount` puts `base_link` (with an inertial of its own, which never moves and so
    does not enter the dynamics) on `world`, and joint1's origin is its inverse: the two compose to the
    joints file's identity origin;
  - link2's and link4's <inertial><origin> are turned (rpy), their inertias written in the turned axes;
  - link3's body is split into link3 and a fixed child `link3_cover` (joint `link3_cover_mount`, turned and
    shifted; its inertial turned again) whose masses, centres and inertias add up, by the parallel-axis
    theorem, to the joints file's link 3;
  - two fixed joints after joint6, `tool_flange` and `tcp_joint`, make the tool transform.
  Numbers are written with 17 significant digits so that the import reproduces the joints file to 1e-12.
-->
<robot name="puma560_urdf">
  <link name="world"/>
  <joint name="base_mount" type="fixed">
    <parent link="world"/>
    <child link="base_link"/>
    <origin xyz="0.1 -0.2 0.05" rpy="0.0 0.0 0.3"/>
  </joint>
  <link name="base_link">
    <inertial>
      <origin xyz="0.0 0.0 0.3" rpy="0.0 0.0 0.0"/>
      <mass value="20.0"/>
      <inertia ixx="1.0" ixy="0.0" ixz="0.0" iyy="1.0" iyz="0.0" izz="0.5"/>
    </inertial>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="-0.03642960758029269 0.22061931849125518 -0.05" rpy="0.0 -0.0 -0.29999999999999993"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.792526803190927" upper="2.792526803190927" velocity="3.0" effort="97.6"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.0 0.0 0.67183" rpy="0.0 0.0 0.0"/>
      <mass value="0.0"/>
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.35"/>
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.0 0.0 0.67183" rpy="1.5707963267948966 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.7853981633974483" upper="3.9269908169872414" velocity="3.0" effort="186.4"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.068 0.006 0.2275" rpy="0.0 0.0 1.5707963267948966"/>
      <mass value="17.4"/>
      <inertia ixx="0.524" ixy="2.4125541943202857e-17" ixz="0.0" iyy="0.13" iyz="0.0" izz="0.539"/>
    </inertial>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.4318 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.9269908169872414" upper="0.7853981633974483" velocity="3.0" effort="89.4"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0.0 0.05 0.17415" rpy="0.0 0.0 0.0"/>
      <mass value="3.0"/>
      <inertia ixx="0.033" ixy="0.0" ixz="0.0" iyy="0.00625" iyz="0.0" izz="0.043"/>
    </inertial>
  </link>
  <joint name="link3_cover_mount" type="fixed">
    <parent link="link3"/>
    <child link="link3_cover"/>
    <origin xyz="0.02 0.05 0.1" rpy="0.4 0.09999999999999999 -0.7"/>
  </joint>
  <link name="link3_cover">
    <inertial>
      <origin xyz="-0.054147475024203535 0.042172323873827564 0.02808304535610652" rpy="-0.2 0.3 0.25"/>
      <mass value="1.8"/>
      <inertia ixx="0.026990942160794822" ixy="0.006759665892355858" ixz="-0.004727896402394753" iyy="0.01002656165347073" iyz="0.007364395960461928" izz="0.03723249618573445"/>
    </inertial>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.0203 0.0 0.15005" rpy="-1.5707963267948966 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.9198621771937625" upper="2.9670597283903604" velocity="5.0" effort="24.2"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0.0 0.0 0.45080000000000003" rpy="0.3 -0.2 0.5"/>
      <mass value="0.82"/>
      <inertia ixx="0.0017802652485007214" ixy="-2.8770247249192224e-05" ixz="-9.300638798556498e-05" iyy="0.0017580573828451854" iyz="-0.00013558907889956435" izz="0.0013616773686540933"/>
    </inertial>
  </link>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0.0 0.0 0.4318" rpy="1.5707963267948966 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7453292519943295" upper="1.7453292519943295" velocity="5.0" effort="20.1"/>
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
      <mass value="0.34"/>
      <inertia ixx="0.0003" ixy="0.0" ixz="0.0" iyy="0.0003" iyz="0.0" izz="0.0004"/>
    </inertial>
  </link>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0.0 0.0 0.0" rpy="-1.5707963267948966 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.642575810304916" upper="4.642575810304916" velocity="5.0" effort="21.3"/>
  </joint>
  <link name="link6">
    <inertial>
      <origin xyz="0.0 0.0 0.032" rpy="0.0 0.0 0.0"/>
      <mass value="0.09"/>
      <inertia ixx="0.00015" ixy="0.0" ixz="0.0" iyy="0.00015" iyz="0.0" izz="4e-05"/>
    </inertial>
  </link>
  <joint name="tool_flange" type="fixed">
    <parent link="link6"/>
    <child link="flange"/>
    <origin xyz="0 0 0.05" rpy="0 0 0.4"/>
  </joint>
  <link name="flange"/>
  <joint name="tcp_joint" type="fixed">
    <parent link="flange"/>
    <child link="tcp"/>
    <origin xyz="0.01 0 0.1" rpy="0 0.2 0"/>
  </joint>
  <link name="tcp"/>
</robot>
