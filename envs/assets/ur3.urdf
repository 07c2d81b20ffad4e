<?xml version="1.0"?>
<!-- UR3 (no gripper) written from the standard DH parameters:
     a = [0, -0.24365, -0.21325, 0, 0, 0] m, d = [0.1519, 0, 0, 0.11235, 0.08535, 0.0819] m,
     alpha = [pi/2, 0, 0, pi/2, -pi/2, 0].
     Link i holds DH frame i-1 rotated by q_i; the origin of joint i+1 is the fixed DH part Tz(d_i) Tx(a_i) Rx(alpha_i),
     so tool0 coincides with DH frame 6. Geometry is one capsule-like cylinder per link (kinematic use only);
     masses are rough figures so that PyBullet accepts the model. Joint ranges are the UR3 +-360 deg. -->
<robot name="ur3">
  <material name="grey"><color rgba="0.7 0.7 0.7 1"/></material>
  <material name="blue"><color rgba="0.2 0.4 0.8 1"/></material>
  <link name="base_link">
    <inertial><origin xyz="0 0 0.03"/><mass value="2.0"/><inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.004"/></inertial>
    <visual><origin xyz="0 0 0.03"/><geometry><cylinder radius="0.06" length="0.06"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0 0 0.03"/><geometry><cylinder radius="0.06" length="0.06"/></geometry></collision>
  </link>
  <link name="shoulder_link">
    <inertial><origin xyz="0 0 0.07595"/><mass value="2.0"/><inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/></inertial>
    <visual><origin xyz="0 0 0.07595" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.1519"/></geometry><material name="blue"/></visual>
    <collision><origin xyz="0 0 0.07595" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.1519"/></geometry></collision>
  </link>
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/><child link="shoulder_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307" upper="6.283185307" effort="56" velocity="3.14"/>
  </joint>
  <link name="upper_arm_link">
    <inertial><origin xyz="-0.121825 0 0"/><mass value="3.42"/><inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/></inertial>
    <visual><origin xyz="-0.121825 0 0" rpy="0 -1.5708 0"/><geometry><cylinder radius="0.045" length="0.24365"/></geometry><material name="blue"/></visual>
    <collision><origin xyz="-0.121825 0 0" rpy="0 -1.5708 0"/><geometry><cylinder radius="0.045" length="0.24365"/></geometry></collision>
  </link>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/><child link="upper_arm_link"/>
    <origin xyz="0 0 0.1519" rpy="1.570796327 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307" upper="6.283185307" effort="56" velocity="3.14"/>
  </joint>
  <link name="forearm_link">
    <inertial><origin xyz="-0.106625 0 0"/><mass value="1.26"/><inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/></inertial>
    <visual><origin xyz="-0.106625 0 0" rpy="0 -1.5708 0"/><geometry><cylinder radius="0.038" length="0.21325"/></geometry><material name="blue"/></visual>
    <collision><origin xyz="-0.106625 0 0" rpy="0 -1.5708 0"/><geometry><cylinder radius="0.038" length="0.21325"/></geometry></collision>
  </link>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/><child link="forearm_link"/>
    <origin xyz="-0.24365 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307" upper="6.283185307" effort="56" velocity="3.14"/>
  </joint>
  <link name="wrist_1_link">
    <inertial><origin xyz="0 0 0.056175"/><mass value="0.8"/><inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/></inertial>
    <visual><origin xyz="0 0 0.056175" rpy="0 0 0"/><geometry><cylinder radius="0.032" length="0.11235"/></geometry><material name="blue"/></visual>
    <collision><origin xyz="0 0 0.056175" rpy="0 0 0"/><geometry><cylinder radius="0.032" length="0.11235"/></geometry></collision>
  </link>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/><child link="wrist_1_link"/>
    <origin xyz="-0.21325 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307" upper="6.283185307" effort="56" velocity="3.14"/>
  </joint>
  <link name="wrist_2_link">
    <inertial><origin xyz="0 0 0.042675"/><mass value="0.8"/><inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/></inertial>
    <visual><origin xyz="0 0 0.042675" rpy="0 0 0"/><geometry><cylinder radius="0.032" length="0.08535"/></geometry><material name="blue"/></visual>
    <collision><origin xyz="0 0 0.042675" rpy="0 0 0"/><geometry><cylinder radius="0.032" length="0.08535"/></geometry></collision>
  </link>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/><child link="wrist_2_link"/>
    <origin xyz="0 0 0.11235" rpy="1.570796327 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307" upper="6.283185307" effort="56" velocity="3.14"/>
  </joint>
  <link name="wrist_3_link">
    <inertial><origin xyz="0 0 0.04095"/><mass value="0.35"/><inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/></inertial>
    <visual><origin xyz="0 0 0.04095" rpy="0 0 0"/><geometry><cylinder radius="0.032" length="0.0819"/></geometry><material name="blue"/></visual>
    <collision><origin xyz="0 0 0.04095" rpy="0 0 0"/><geometry><cylinder radius="0.032" length="0.0819"/></geometry></collision>
  </link>
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/><child link="wrist_3_link"/>
    <origin xyz="0 0 0.08535" rpy="-1.570796327 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307" upper="6.283185307" effort="56" velocity="3.14"/>
  </joint>
  <link name="tool0">
    <inertial><mass value="0.001"/><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial>
  </link>
  <joint name="tool0_fixed_joint" type="fixed">
    <parent link="wrist_3_link"/><child link="tool0"/><origin xyz="0 0 0.0819" rpy="0 0 0"/>
  </joint>
</robot>
