<?xml version="1.0"?>
<!--
  HRP-4C model of this project: the one source of robot figures for the CasADi code
  generation (FMU kinematics, gain design) and for the PyBullet plant.
  Joint tree, origins, axes, limits, masses, centres of mass and inertias are carried over
  from the public HRP-4C description, Copyright (c) 2023 CNRS-AIST JRL, BSD-3-Clause (see NOTICE).
  Changes made by this project:
  - primitive boxes for visual and collision geometry, sized from the bounding boxes of the
    original meshes; the ground contact is the sole box only (the contact polygon of the foot);
  - inertia tensors made positive definite (eigenvalues floored at 1e-3 of the largest, and
    the triangle inequality of principal moments enforced): marked "made positive definite";
  - R_SOLE_LINK / L_SOLE_LINK on fixed joints R_ANKLE_FT / L_ANKLE_FT, 0.093 m below the
    ankle-roll joint: the sole plane and the 6-axis force/torque sensor frame;
  - IMU_LINK on the fixed joint BODY_IMU at the pelvis (BODY) origin: the IMU frame;
  - effort (torque limits, N.m): legs 300, chest 200, arms 100, neck 50, hands and face 10;
  - joints listed in the HRP-4C joint-id order (right leg, left leg, chest, neck, face,
    right arm, left arm): this order is the order of every joint vector in the project.
-->
<robot name="HRP4C">
  <material name="body"><color rgba="0.85 0.85 0.88 1"/></material>
  <material name="joint"><color rgba="0.35 0.38 0.45 1"/></material>
  <material name="sole"><color rgba="0.15 0.15 0.15 1"/></material>
  <material name="face"><color rgba="0.95 0.85 0.75 1"/></material>
  <link name="BODY">
    <inertial>
      <origin xyz="-0.0228556 0.00088722 0.141175" rpy="0 0 0"/>
      <mass value="7.64947"/>
      <inertia ixx="0.0627264" ixy="-0.00020122" ixz="0.00128172" iyy="0.0309063" iyz="-0.00084433" izz="0.059522"/>
    </inertial>
    <visual><origin xyz="-0.0384 0.0003 0.1342" rpy="0 0 0"/><geometry><box size="0.2188 0.313 0.2612"/></geometry><material name="body"/></visual>
    <collision><origin xyz="-0.0384 0.0003 0.1342" rpy="0 0 0"/><geometry><box size="0.2188 0.313 0.2612"/></geometry></collision>
  </link>
  <link name="IMU_LINK">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.01"/><inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/></inertial>
  </link>
  <joint name="BODY_IMU" type="fixed"><parent link="BODY"/><child link="IMU_LINK"/><origin xyz="0 0 0" rpy="0 0 0"/></joint>
  <link name="R_HIP_Y_LINK">
    <inertial>
      <origin xyz="-0.0166766 2e-08 0.0499313" rpy="0 0 0"/>
      <mass value="1.17303"/>
      <inertia ixx="0.00156518" ixy="-2.8e-07" ixz="-0.00048566" iyy="0.00238908" iyz="-2.64063e-19" izz="0.00154583"/>
    </inertial>
    <visual><origin xyz="-0.01745 5e-05 0.02025" rpy="0 0 0"/><geometry><box size="0.1449 0.0999 0.1095"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="R_HIP_Y" type="revolute">
    <parent link="BODY"/>
    <child link="R_HIP_Y_LINK"/>
    <origin xyz="0 -0.0875 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.785398" upper="0.785398" velocity="8.75625" effort="300"/>
  </joint>
  <link name="R_HIP_R_LINK">
    <inertial>
      <origin xyz="-0.00431692 0.00595121 -0.00052352" rpy="0 0 0"/>
      <mass value="0.60422"/>
      <inertia ixx="0.000480067" ixy="-1.508e-05" ixz="-6.5e-07" iyy="0.000307863" iyz="2.39e-06" izz="0.000637985"/>
    </inertial>
    <visual><origin xyz="-0.00995 0.0003 0.0002" rpy="0 0 0"/><geometry><box size="0.1287 0.1294 0.1284"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="R_HIP_R" type="revolute">
    <parent link="R_HIP_Y_LINK"/>
    <child link="R_HIP_R_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.436332" upper="0.436332" velocity="5.45223" effort="300"/>
  </joint>
  <link name="R_HIP_P_LINK">
    <inertial>
      <origin xyz="0.00318782 0.0158562 -0.18563" rpy="0 0 0"/>
      <mass value="2.3407"/>
      <inertia ixx="0.032736" ixy="-1.208e-05" ixz="0.0005174" iyy="0.0317847" iyz="0.00105777" izz="0.00248556"/>
    </inertial>
    <visual><origin xyz="-0.01315 0.00105 -0.17085" rpy="0 0 0"/><geometry><box size="0.1497 0.1469 0.4063"/></geometry><material name="body"/></visual>
    <collision><origin xyz="-0.01315 0.00105 -0.17085" rpy="0 0 0"/><geometry><box size="0.1497 0.1469 0.4063"/></geometry></collision>
  </link>
  <joint name="R_HIP_P" type="revolute">
    <parent link="R_HIP_R_LINK"/>
    <child link="R_HIP_P_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.3439" upper="0.418879" velocity="5.41837" effort="300"/>
  </joint>
  <link name="R_KNEE_P_LINK">
    <inertial>
      <origin xyz="-0.0107415 -0.0001061 -0.153541" rpy="0 0 0"/>
      <mass value="2.21075"/>
      <inertia ixx="0.0196777" ixy="8.54e-06" ixz="-0.00022695" iyy="0.0199623" iyz="0.00045369" izz="0.00143037"/>
    </inertial>
    <visual><origin xyz="-0.01365 0.0019 -0.17365" rpy="0 0 0"/><geometry><box size="0.1087 0.107 0.4073"/></geometry><material name="body"/></visual>
    <collision><origin xyz="-0.01365 0.0019 -0.17365" rpy="0 0 0"/><geometry><box size="0.1087 0.107 0.4073"/></geometry></collision>
  </link>
  <joint name="R_KNEE_P" type="revolute">
    <parent link="R_HIP_P_LINK"/>
    <child link="R_KNEE_P_LINK"/>
    <origin xyz="0 0.01905 -0.35" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0123544" upper="2.17656" velocity="4.05748" effort="300"/>
  </joint>
  <link name="R_ANKLE_P_LINK">
    <inertial>
      <origin xyz="0.00368911 0.00015844 0.00129883" rpy="0 0 0"/>
      <mass value="0.278175"/>
      <inertia ixx="8.40608e-05" ixy="-1.6e-07" ixz="1.33e-06" iyy="0.000161205" iyz="7e-08" izz="0.000179805"/>
    </inertial>
    <visual><origin xyz="0.0099 0.00025 5e-05" rpy="0 0 0"/><geometry><box size="0.0854 0.0855 0.0851"/></geometry><material name="body"/></visual>
  </link>
  <joint name="R_ANKLE_P" type="revolute">
    <parent link="R_KNEE_P_LINK"/>
    <child link="R_ANKLE_P_LINK"/>
    <origin xyz="0 0 -0.341151" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.989739" upper="0.266898" velocity="4.6285" effort="300"/>
  </joint>
  <link name="R_ANKLE_R_LINK">
    <inertial>
      <origin xyz="0.0461517 -0.00219566 -0.0640623" rpy="0 0 0"/>
      <mass value="1.47483"/>
      <inertia ixx="0.000967395" ixy="1.58e-06" ixz="-0.00010744" iyy="0.00120088" iyz="-4.09e-06" izz="0.000930244"/>
    </inertial>
    <visual><origin xyz="0.05405 -0.0106 -0.03615" rpy="0 0 0"/><geometry><box size="0.2717 0.1236 0.1137"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="R_ANKLE_R" type="revolute">
    <parent link="R_ANKLE_P_LINK"/>
    <child link="R_ANKLE_R_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.593412" upper="0.593412" velocity="9.75325" effort="300"/>
  </joint>
  <link name="R_SOLE_LINK">
    <inertial><origin xyz="0.02 -0.01 0.005" rpy="0 0 0"/><mass value="0.01"/><inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/></inertial>
    <visual><origin xyz="0.02 -0.01 0.005" rpy="0 0 0"/><geometry><box size="0.16 0.076 0.01"/></geometry><material name="sole"/></visual>
    <collision><origin xyz="0.02 -0.01 0.005" rpy="0 0 0"/><geometry><box size="0.16 0.076 0.01"/></geometry></collision>
  </link>
  <joint name="R_ANKLE_FT" type="fixed"><parent link="R_ANKLE_R_LINK"/><child link="R_SOLE_LINK"/><origin xyz="0 0 -0.093" rpy="0 0 0"/></joint>
  <link name="L_HIP_Y_LINK">
    <inertial>
      <origin xyz="-0.0166766 2e-08 0.0499313" rpy="0 0 0"/>
      <mass value="1.17303"/>
      <inertia ixx="0.00156518" ixy="-2.8e-07" ixz="-0.00048566" iyy="0.00238908" iyz="-2.64063e-19" izz="0.00154583"/>
    </inertial>
    <visual><origin xyz="-0.01745 5e-05 0.02025" rpy="0 0 0"/><geometry><box size="0.1449 0.0999 0.1095"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="L_HIP_Y" type="revolute">
    <parent link="BODY"/>
    <child link="L_HIP_Y_LINK"/>
    <origin xyz="0 0.0875 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.785398" upper="0.785398" velocity="8.75625" effort="300"/>
  </joint>
  <link name="L_HIP_R_LINK">
    <inertial>
      <origin xyz="-0.00431692 0.00595121 -0.00052352" rpy="0 0 0"/>
      <mass value="0.60422"/>
      <inertia ixx="0.000480067" ixy="-1.508e-05" ixz="-6.5e-07" iyy="0.000307863" iyz="2.39e-06" izz="0.000637985"/>
    </inertial>
    <visual><origin xyz="-0.00995 0.0003 0.0002" rpy="0 0 0"/><geometry><box size="0.1287 0.1294 0.1284"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="L_HIP_R" type="revolute">
    <parent link="L_HIP_Y_LINK"/>
    <child link="L_HIP_R_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.436332" upper="0.436332" velocity="5.45223" effort="300"/>
  </joint>
  <link name="L_HIP_P_LINK">
    <inertial>
      <origin xyz="0.0031818 -0.00497534 -0.185489" rpy="0 0 0"/>
      <mass value="2.36303"/>
      <inertia ixx="0.0332538" ixy="7.405e-05" ixz="0.00051692" iyy="0.0321033" iyz="-0.00226711" izz="0.00270107"/>
    </inertial>
    <visual><origin xyz="-0.0129 -0.00115 -0.16955" rpy="0 0 0"/><geometry><box size="0.1494 0.1471 0.4009"/></geometry><material name="body"/></visual>
    <collision><origin xyz="-0.0129 -0.00115 -0.16955" rpy="0 0 0"/><geometry><box size="0.1494 0.1471 0.4009"/></geometry></collision>
  </link>
  <joint name="L_HIP_P" type="revolute">
    <parent link="L_HIP_R_LINK"/>
    <child link="L_HIP_P_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.3439" upper="0.418879" velocity="5.41837" effort="300"/>
  </joint>
  <link name="L_KNEE_P_LINK">
    <inertial>
      <origin xyz="-0.0107415 -0.0001061 -0.153541" rpy="0 0 0"/>
      <mass value="2.21475"/>
      <inertia ixx="0.0197133" ixy="8.54e-06" ixz="-0.00022695" iyy="0.0199984" iyz="0.00045369" izz="0.00143296"/>
    </inertial>
    <visual><origin xyz="-0.01355 -0.00205 -0.17365" rpy="0 0 0"/><geometry><box size="0.1085 0.1071 0.4073"/></geometry><material name="body"/></visual>
    <collision><origin xyz="-0.01355 -0.00205 -0.17365" rpy="0 0 0"/><geometry><box size="0.1085 0.1071 0.4073"/></geometry></collision>
  </link>
  <joint name="L_KNEE_P" type="revolute">
    <parent link="L_HIP_P_LINK"/>
    <child link="L_KNEE_P_LINK"/>
    <origin xyz="0 -0.01905 -0.35" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0123544" upper="2.17656" velocity="4.05748" effort="300"/>
  </joint>
  <link name="L_ANKLE_P_LINK">
    <inertial>
      <origin xyz="0.00368911 0.00015844 0.00129883" rpy="0 0 0"/>
      <mass value="0.278175"/>
      <inertia ixx="8.40608e-05" ixy="-1.6e-07" ixz="1.33e-06" iyy="0.000161205" iyz="7e-08" izz="0.000179805"/>
    </inertial>
    <visual><origin xyz="0.0099 0.00025 5e-05" rpy="0 0 0"/><geometry><box size="0.0854 0.0855 0.0851"/></geometry><material name="body"/></visual>
  </link>
  <joint name="L_ANKLE_P" type="revolute">
    <parent link="L_KNEE_P_LINK"/>
    <child link="L_ANKLE_P_LINK"/>
    <origin xyz="0 0 -0.341151" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.989739" upper="0.266898" velocity="4.6285" effort="300"/>
  </joint>
  <link name="L_ANKLE_R_LINK">
    <inertial>
      <origin xyz="0.0461517 0.00219566 -0.0640623" rpy="0 0 0"/>
      <mass value="1.47483"/>
      <inertia ixx="0.000969695" ixy="-1.58e-06" ixz="-0.00010744" iyy="0.00120373" iyz="4.09e-06" izz="0.000932455"/>
    </inertial>
    <visual><origin xyz="0.0537 0.0112 -0.0353" rpy="0 0 0"/><geometry><box size="0.2712 0.1246 0.1154"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="L_ANKLE_R" type="revolute">
    <parent link="L_ANKLE_P_LINK"/>
    <child link="L_ANKLE_R_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.593412" upper="0.593412" velocity="9.75325" effort="300"/>
  </joint>
  <link name="L_SOLE_LINK">
    <inertial><origin xyz="0.02 0.01 0.005" rpy="0 0 0"/><mass value="0.01"/><inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/></inertial>
    <visual><origin xyz="0.02 0.01 0.005" rpy="0 0 0"/><geometry><box size="0.16 0.076 0.01"/></geometry><material name="sole"/></visual>
    <collision><origin xyz="0.02 0.01 0.005" rpy="0 0 0"/><geometry><box size="0.16 0.076 0.01"/></geometry></collision>
  </link>
  <joint name="L_ANKLE_FT" type="fixed"><parent link="L_ANKLE_R_LINK"/><child link="L_SOLE_LINK"/><origin xyz="0 0 -0.093" rpy="0 0 0"/></joint>
  <link name="CHEST_P_LINK">
    <inertial>
      <origin xyz="-0.00431692 0.00595121 -0.00052352" rpy="0 0 0"/>
      <mass value="0.60422"/>
      <inertia ixx="0.000480067" ixy="-1.508e-05" ixz="-6.5e-07" iyy="0.000307863" iyz="2.39e-06" izz="0.000637985"/>
    </inertial>
    <visual><origin xyz="-0.00995 0.0003 0.0002" rpy="0 0 0"/><geometry><box size="0.1287 0.1294 0.1284"/></geometry><material name="body"/></visual>
  </link>
  <joint name="CHEST_P" type="revolute">
    <parent link="BODY"/>
    <child link="CHEST_P_LINK"/>
    <origin xyz="0.01 0 0.197" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.20944" upper="0.523599" velocity="5.41837" effort="200"/>
  </joint>
  <link name="CHEST_R_LINK">
    <inertial>
      <origin xyz="-0.0166766 2e-08 0.0499313" rpy="0 0 0"/>
      <mass value="1.17303"/>
      <inertia ixx="0.00156518" ixy="-2.8e-07" ixz="-0.00048566" iyy="0.00238908" iyz="-2.64063e-19" izz="0.00154583"/>
    </inertial>
    <visual><origin xyz="-0.01745 5e-05 0.02025" rpy="0 0 0"/><geometry><box size="0.1449 0.0999 0.1095"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="CHEST_R" type="revolute">
    <parent link="CHEST_P_LINK"/>
    <child link="CHEST_R_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.436332" upper="0.436332" velocity="5.45223" effort="200"/>
  </joint>
  <link name="CHEST_Y_LINK">
    <inertial>
      <origin xyz="-0.0271791 -0.00315907 0.204679" rpy="0 0 0"/>
      <mass value="7.06687"/>
      <inertia ixx="0.0667947" ixy="-8.608e-05" ixz="0.00538019" iyy="0.0542495" iyz="-0.00036618" izz="0.0384864"/>
    </inertial>
    <visual><origin xyz="-0.026 -0.00295 0.20465" rpy="0 0 0"/><geometry><box size="0.2342 0.2607 0.4467"/></geometry><material name="body"/></visual>
    <collision><origin xyz="-0.026 -0.00295 0.20465" rpy="0 0 0"/><geometry><box size="0.2342 0.2607 0.4467"/></geometry></collision>
  </link>
  <joint name="CHEST_Y" type="revolute">
    <parent link="CHEST_R_LINK"/>
    <child link="CHEST_Y_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.610865" upper="0.610865" velocity="5.81572" effort="200"/>
  </joint>
  <link name="NECK_Y_LINK">
    <inertial>
      <origin xyz="-0.00096033 0.00755251 -0.0459711" rpy="0 0 0"/>
      <mass value="0.339107"/>
      <inertia ixx="0.00017816" ixy="5.06e-06" ixz="-5.63e-06" iyy="0.00018286" iyz="-1.05e-06" izz="0.00017778"/>
    </inertial>
    <visual><origin xyz="0 0 -0.05" rpy="0 0 0"/><geometry><box size="0.09 0.09 0.06"/></geometry><material name="body"/></visual>
  </link>
  <joint name="NECK_Y" type="revolute">
    <parent link="CHEST_Y_LINK"/>
    <child link="NECK_Y_LINK"/>
    <origin xyz="-0.04 0 0.434" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.22173" upper="1.22173" velocity="4.03833" effort="50"/>
  </joint>
  <link name="NECK_R_LINK">
    <inertial>
      <origin xyz="-0.00874639 0.00266105 -9.1e-07" rpy="0 0 0"/>
      <mass value="0.248472"/>
      <inertia ixx="4.275e-05" ixy="5.79e-06" ixz="-4.1359e-24" iyy="9.459e-05" iyz="1e-08" izz="0.00010951"/>
    </inertial>
    <visual><origin xyz="-0.00505 0.00025 0.0001" rpy="0 0 0"/><geometry><box size="0.0991 0.0995 0.139"/></geometry><material name="body"/></visual>
  </link>
  <joint name="NECK_R" type="revolute">
    <parent link="NECK_Y_LINK"/>
    <child link="NECK_R_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.401426" upper="0.401426" velocity="4.03833" effort="50"/>
  </joint>
  <link name="NECK_P_LINK">
    <inertial>
      <origin xyz="-0.00165369 -0.00587094 0.0161225" rpy="0 0 0"/>
      <mass value="0.0201469"/>
      <inertia ixx="7.45e-06" ixy="1.2e-07" ixz="2.5e-07" iyy="3.96e-06" iyz="-1.33e-06" izz="4.76e-06"/>
    </inertial>
    <visual><origin xyz="0.0203 0.0007 0.0683" rpy="0 0 0"/><geometry><box size="0.2022 0.1746 0.2116"/></geometry><material name="body"/></visual>
    <collision><origin xyz="0.0203 0.0007 0.0683" rpy="0 0 0"/><geometry><box size="0.2022 0.1746 0.2116"/></geometry></collision>
  </link>
  <joint name="NECK_P" type="revolute">
    <parent link="NECK_R_LINK"/>
    <child link="NECK_P_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.523599" upper="0.436332" velocity="4.03833" effort="50"/>
  </joint>
  <link name="EYEBROW_P_LINK">
    <inertial>
      <origin xyz="0.108 0 0.009" rpy="0 0 0"/>
      <mass value="0.3735"/>
      <inertia ixx="3.4609657338530145e-05" ixy="-5.555503423999466e-19" ixz="-0.0003626766971542218" iyy="0.004386760000000001" iyz="7.81589971022986e-19" izz="0.004356530275076114"/> <!-- made positive definite -->
    </inertial>
    <visual><origin xyz="0.1209 0 0.0081" rpy="0 0 0"/><geometry><box size="0.01 0.1 0.016"/></geometry><material name="face"/></visual>
  </link>
  <joint name="EYEBROW_P" type="revolute">
    <parent link="NECK_P_LINK"/>
    <child link="EYEBROW_P_LINK"/>
    <origin xyz="-0.0357313 0 0.0900806" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.0575959" upper="0" velocity="2.04963" effort="10"/>
  </joint>
  <link name="EYELID_P_LINK">
    <inertial>
      <origin xyz="0.012 0 -0.021" rpy="0 0 0"/>
      <mass value="0.3735"/>
      <inertia ixx="0.00016476431372377417" ixy="4.262705196418456e-21" ixz="9.402494974047358e-05" iyy="0.00021850000000000016" iyz="2.9226559464984854e-20" izz="5.394634012931257e-05"/> <!-- made positive definite -->
    </inertial>
    <visual><origin xyz="0.00535 -5e-05 0.008" rpy="0 0 0"/><geometry><box size="0.0197 0.0319 0.0156"/></geometry><material name="face"/></visual>
  </link>
  <joint name="EYELID_P" type="revolute">
    <parent link="NECK_P_LINK"/>
    <child link="EYELID_P_LINK"/>
    <origin xyz="0.082 0.0315 0.0596149" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.575959" velocity="15.096" effort="10"/>
  </joint>
  <link name="EYE_P_LINK">
    <inertial>
      <origin xyz="0.021 0 0" rpy="0 0 0"/>
      <mass value="0.3735"/>
      <inertia ixx="1.6471e-07" ixy="0" ixz="0" iyy="0.00016471" iyz="0" izz="0.00016471"/> <!-- made positive definite -->
    </inertial>
    <visual><origin xyz="-5e-05 -0.0314 0" rpy="0 0 0"/><geometry><box size="0.0297 0.0928 0.0298"/></geometry><material name="face"/></visual>
  </link>
  <joint name="EYE_P" type="revolute">
    <parent link="NECK_P_LINK"/>
    <child link="EYE_P_LINK"/>
    <origin xyz="0.0816179 0.0315 0.0596149" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.165806" upper="0.165806" velocity="25.6204" effort="10"/>
  </joint>
  <link name="EYE_Y_LINK">
    <inertial>
      <origin xyz="0.021 0 0" rpy="0 0 0"/>
      <mass value="0.3735"/>
      <inertia ixx="1.6471e-07" ixy="0" ixz="0" iyy="0.00016471" iyz="0" izz="0.00016471"/> <!-- made positive definite -->
    </inertial>
    <visual><origin xyz="0.01015 0 5e-05" rpy="0 0 0"/><geometry><box size="0.0115 0.0114 0.0113"/></geometry><material name="face"/></visual>
  </link>
  <joint name="EYE_Y" type="revolute">
    <parent link="EYE_P_LINK"/>
    <child link="EYE_Y_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.610865" upper="0.610865" velocity="12.8102" effort="10"/>
  </joint>
  <link name="MOUTH_P_LINK">
    <inertial>
      <origin xyz="0.057 0 -0.027" rpy="0 0 0"/>
      <mass value="0.3735"/>
      <inertia ixx="0.0002734969377379647" ixy="9.175688069763088e-19" ixz="0.0005742435535848662" iyy="0.0014857800000000014" iyz="5.021501379447472e-19" izz="0.0012137730546182886"/> <!-- made positive definite -->
    </inertial>
    <visual><origin xyz="0.0487 0 -0.0275" rpy="0 0 0"/><geometry><box size="0.017 0.05 0.01"/></geometry><material name="face"/></visual>
  </link>
  <joint name="MOUTH_P" type="revolute">
    <parent link="NECK_P_LINK"/>
    <child link="MOUTH_P_LINK"/>
    <origin xyz="0.0389284 0 0.00507761" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.174533" velocity="7.22035" effort="10"/>
  </joint>
  <link name="LOWERLIP_P_LINK">
    <inertial>
      <origin xyz="0.009 0 0.012" rpy="0 0 0"/>
      <mass value="0.3735"/>
      <inertia ixx="5.680921155133915e-05" ixy="3.314996558447064e-18" ixz="-0.00040297610565117383" iyy="0.00307913" iyz="1.3095807104257967e-18" izz="0.003025403852509886"/> <!-- made positive definite -->
    </inertial>
    <visual><origin xyz="0 0 0.015" rpy="0 0 0"/><geometry><box size="0.01 0.03 0.005"/></geometry><material name="face"/></visual>
  </link>
  <joint name="LOWERLIP_P" type="revolute">
    <parent link="MOUTH_P_LINK"/>
    <child link="LOWERLIP_P_LINK"/>
    <origin xyz="0.0573582 0 -0.0274567" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.436332" velocity="36.9631" effort="10"/>
  </joint>
  <link name="UPPERLIP_P_LINK">
    <inertial>
      <origin xyz="0.009 0 -0.012" rpy="0 0 0"/>
      <mass value="0.3735"/>
      <inertia ixx="5.381227122190776e-05" ixy="-2.9827238117194863e-20" ixz="4.0296972557429605e-05" iyy="8.404e-05" iyz="3.355269868181854e-20" izz="3.030736878570753e-05"/> <!-- made positive definite -->
    </inertial>
    <visual><origin xyz="0 0 -0.015" rpy="0 0 0"/><geometry><box size="0.01 0.03 0.005"/></geometry><material name="face"/></visual>
  </link>
  <joint name="UPPERLIP_P" type="revolute">
    <parent link="NECK_P_LINK"/>
    <child link="UPPERLIP_P_LINK"/>
    <origin xyz="0.102 0 0.012" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.436332" upper="0" velocity="49.8857" effort="10"/>
  </joint>
  <link name="CHEEK_P_LINK">
    <inertial>
      <origin xyz="0.06 0 0.012" rpy="0 0 0"/>
      <mass value="0.3735"/>
      <inertia ixx="5.5128298374000865e-05" ixy="-5.170712390274961e-19" ixz="-0.0002686503410965442" iyy="0.0013983799999999994" iyz="-3.616416692551755e-19" izz="0.0013446539316264222"/> <!-- made positive definite -->
    </inertial>
    <visual><origin xyz="0.1266 0 0.0026" rpy="0 0 0"/><geometry><box size="0.01 0.07 0.01"/></geometry><material name="face"/></visual>
  </link>
  <joint name="CHEEK_P" type="revolute">
    <parent link="NECK_P_LINK"/>
    <child link="CHEEK_P_LINK"/>
    <origin xyz="-0.0265164 0 0.0255761" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.0575959" upper="0" velocity="1.83003" effort="10"/>
  </joint>
  <link name="R_SHOULDER_P_LINK">
    <inertial>
      <origin xyz="0.00162613 0.0352711 0.00032585" rpy="0 0 0"/>
      <mass value="0.41205"/>
      <inertia ixx="0.000364016" ixy="8e-08" ixz="-5.8e-07" iyy="0.00013636" iyz="-2.99e-06" izz="0.000367159"/>
    </inertial>
    <visual><origin xyz="-5e-05 0.04235 0" rpy="0 0 0"/><geometry><box size="0.0793 0.1467 0.0796"/></geometry><material name="body"/></visual>
  </link>
  <joint name="R_SHOULDER_P" type="revolute">
    <parent link="CHEST_Y_LINK"/>
    <child link="R_SHOULDER_P_LINK"/>
    <origin xyz="-0.04 -0.16 0.285" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.56563" upper="1.0472" velocity="2.90786" effort="100"/>
  </joint>
  <link name="R_SHOULDER_R_LINK">
    <inertial>
      <origin xyz="0.00306386 -0.00168295 -0.0438792" rpy="0 0 0"/>
      <mass value="0.578106"/>
      <inertia ixx="0.0006259" ixy="-2.87e-06" ixz="-5.836e-05" iyy="0.000685839" iyz="-2.31e-06" izz="0.000210487"/>
    </inertial>
    <visual><origin xyz="0.0018 -0.0029 -0.0221" rpy="0 0 0"/><geometry><box size="0.0858 0.077 0.0918"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="R_SHOULDER_R" type="revolute">
    <parent link="R_SHOULDER_P_LINK"/>
    <child link="R_SHOULDER_R_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.55334" upper="0.174533" velocity="2.50925" effort="100"/>
  </joint>
  <link name="R_SHOULDER_Y_LINK">
    <inertial>
      <origin xyz="-0.00133297 -0.0019273 -0.175796" rpy="0 0 0"/>
      <mass value="1.20104"/>
      <inertia ixx="0.00624912" ixy="3.82e-06" ixz="-8.525e-05" iyy="0.0062607" iyz="-0.00019039" izz="0.000624828"/>
    </inertial>
    <visual><origin xyz="-0.00165 -0.00045 -0.19005" rpy="0 0 0"/><geometry><box size="0.0779 0.0873 0.2373"/></geometry><material name="joint"/></visual>
    <collision><origin xyz="-0.00165 -0.00045 -0.19005" rpy="0 0 0"/><geometry><box size="0.0779 0.0873 0.2373"/></geometry></collision>
  </link>
  <joint name="R_SHOULDER_Y" type="revolute">
    <parent link="R_SHOULDER_R_LINK"/>
    <child link="R_SHOULDER_Y_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.6057" upper="1.6057" velocity="5.04791" effort="100"/>
  </joint>
  <link name="R_ELBOW_P_LINK">
    <inertial>
      <origin xyz="-0.00193431 -0.010183 -0.0650965" rpy="0 0 0"/>
      <mass value="0.347514"/>
      <inertia ixx="0.00105405" ixy="-1.46e-06" ixz="-7.2e-06" iyy="0.00104137" iyz="-0.00013652" izz="0.000126153"/>
    </inertial>
    <visual><origin xyz="-0.00285 -0.01225 -0.0635" rpy="0 0 0"/><geometry><box size="0.0745 0.0863 0.1514"/></geometry><material name="body"/></visual>
  </link>
  <joint name="R_ELBOW_P" type="revolute">
    <parent link="R_SHOULDER_Y_LINK"/>
    <child link="R_ELBOW_P_LINK"/>
    <origin xyz="0 0 -0.283" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.14675" upper="0.0349066" velocity="2.09104" effort="100"/>
  </joint>
  <link name="R_WRIST_Y_LINK">
    <inertial>
      <origin xyz="-0.00746639 4.7e-06 -0.187222" rpy="0 0 0"/>
      <mass value="0.271653"/>
      <inertia ixx="0.000166659" ixy="3e-08" ixz="1.088e-05" iyy="0.000199809" iyz="1.3e-07" izz="7.37877e-05"/>
    </inertial>
    <visual><origin xyz="-0.00305 -0.00385 -0.18865" rpy="0 0 0"/><geometry><box size="0.0741 0.0591 0.0975"/></geometry><material name="joint"/></visual>
    <collision><origin xyz="-0.00305 -0.00385 -0.18865" rpy="0 0 0"/><geometry><box size="0.0741 0.0591 0.0975"/></geometry></collision>
  </link>
  <joint name="R_WRIST_Y" type="revolute">
    <parent link="R_ELBOW_P_LINK"/>
    <child link="R_WRIST_Y_LINK"/>
    <origin xyz="0 0 0" rpy="-0.174533 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.6057" upper="1.6057" velocity="3.80007" effort="100"/>
  </joint>
  <link name="R_WRIST_R_LINK">
    <inertial>
      <origin xyz="0.0039155 3e-08 -0.0027439" rpy="0 0 0"/>
      <mass value="0.0134204"/>
      <inertia ixx="7.229999999999998e-08" ixy="-2.909033520775153e-22" ixz="1.1159999999999993e-07" iyy="3.1e-07" iyz="2.0118932196107669e-22" izz="2.396999999999999e-07"/> <!-- made positive definite -->
    </inertial>
    <visual><origin xyz="0.01075 -0.0018 -0.09275" rpy="0 0 0"/><geometry><box size="0.1141 0.0486 0.1957"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="R_WRIST_R" type="revolute">
    <parent link="R_WRIST_Y_LINK"/>
    <child link="R_WRIST_R_LINK"/>
    <origin xyz="0 0 -0.222445" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.46608" upper="1.46608" velocity="3.80007" effort="100"/>
  </joint>
  <link name="R_HAND_J0_LINK">
    <inertial>
      <origin xyz="-0.033 2.77556e-17 -0.02" rpy="0 0 0"/>
      <mass value="0.0894"/>
      <inertia ixx="3.585410060710923e-05" ixy="5.1825869087406054e-20" ixz="-5.894297257476446e-05" iyy="0.00013311999999999997" iyz="-7.690985178610838e-21" izz="9.739456010889725e-05"/> <!-- made positive definite -->
    </inertial>
    <visual><origin xyz="0.03 0 -0.0275" rpy="0 0 0"/><geometry><box size="0.02 0.0076 0.055"/></geometry><material name="body"/></visual>
  </link>
  <joint name="R_HAND_J0" type="revolute">
    <parent link="R_WRIST_R_LINK"/>
    <child link="R_HAND_J0_LINK"/>
    <origin xyz="0.025 -0.0046 -0.0526" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.5708" velocity="14.6402" effort="10"/>
  </joint>
  <link name="R_HAND_J1_LINK">
    <inertial>
      <origin xyz="-0.017 0 -0.062" rpy="0 0 0"/>
      <mass value="0.3576"/>
      <inertia ixx="0.0013747131203275965" ixy="-8.855285936298377e-21" ixz="-0.00037653391579175034" iyy="0.00147796" iyz="2.7098947373649853e-19" izz="0.00010472159505784886"/> <!-- made positive definite -->
    </inertial>
    <visual><origin xyz="0 0 -0.04725" rpy="0 0 0"/><geometry><box size="0.05 0.0076 0.0945"/></geometry><material name="body"/></visual>
  </link>
  <joint name="R_HAND_J1" type="revolute">
    <parent link="R_WRIST_R_LINK"/>
    <child link="R_HAND_J1_LINK"/>
    <origin xyz="-0.009 0 -0.0959" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.349066" upper="1.5708" velocity="16.0127" effort="10"/>
  </joint>
  <link name="L_SHOULDER_P_LINK">
    <inertial>
      <origin xyz="0.00162613 -0.0352711 -0.00032585" rpy="0 0 0"/>
      <mass value="0.411823"/>
      <inertia ixx="0.000363816" ixy="-8e-08" ixz="5.8e-07" iyy="0.000136285" iyz="-2.99e-06" izz="0.000366957"/>
    </inertial>
    <visual><origin xyz="-0.00015 -0.04215 0" rpy="0 0 0"/><geometry><box size="0.0793 0.1461 0.0796"/></geometry><material name="body"/></visual>
  </link>
  <joint name="L_SHOULDER_P" type="revolute">
    <parent link="CHEST_Y_LINK"/>
    <child link="L_SHOULDER_P_LINK"/>
    <origin xyz="-0.04 0.16 0.285" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.56563" upper="1.0472" velocity="2.90786" effort="100"/>
  </joint>
  <link name="L_SHOULDER_R_LINK">
    <inertial>
      <origin xyz="0.00306386 -0.00168295 -0.0438792" rpy="0 0 0"/>
      <mass value="0.575832"/>
      <inertia ixx="0.000623439" ixy="-2.87e-06" ixz="-5.836e-05" iyy="0.000683142" iyz="-2.31e-06" izz="0.00020966"/>
    </inertial>
    <visual><origin xyz="0.0017 0.00275 -0.02165" rpy="0 0 0"/><geometry><box size="0.086 0.0773 0.0909"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="L_SHOULDER_R" type="revolute">
    <parent link="L_SHOULDER_P_LINK"/>
    <child link="L_SHOULDER_R_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.174533" upper="1.55334" velocity="2.50925" effort="100"/>
  </joint>
  <link name="L_SHOULDER_Y_LINK">
    <inertial>
      <origin xyz="-0.00133297 -0.0019273 -0.175796" rpy="0 0 0"/>
      <mass value="1.21844"/>
      <inertia ixx="0.00633968" ixy="3.82e-06" ixz="-8.525e-05" iyy="0.00635143" iyz="-0.00019039" izz="0.000633883"/>
    </inertial>
    <visual><origin xyz="-0.0018 0.0005 -0.18995" rpy="0 0 0"/><geometry><box size="0.0774 0.0872 0.2375"/></geometry><material name="joint"/></visual>
    <collision><origin xyz="-0.0018 0.0005 -0.18995" rpy="0 0 0"/><geometry><box size="0.0774 0.0872 0.2375"/></geometry></collision>
  </link>
  <joint name="L_SHOULDER_Y" type="revolute">
    <parent link="L_SHOULDER_R_LINK"/>
    <child link="L_SHOULDER_Y_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.6057" upper="1.6057" velocity="5.04791" effort="100"/>
  </joint>
  <link name="L_ELBOW_P_LINK">
    <inertial>
      <origin xyz="-0.00201792 0.0115728 -0.0651161" rpy="0 0 0"/>
      <mass value="0.338109"/>
      <inertia ixx="0.00101444" ixy="1.4e-06" ixz="-7.63e-06" iyy="0.00101444" iyz="0.00011293" izz="0.000110737"/>
    </inertial>
    <visual><origin xyz="-0.0028 0.0122 -0.06345" rpy="0 0 0"/><geometry><box size="0.0744 0.0864 0.1513"/></geometry><material name="body"/></visual>
  </link>
  <joint name="L_ELBOW_P" type="revolute">
    <parent link="L_SHOULDER_Y_LINK"/>
    <child link="L_ELBOW_P_LINK"/>
    <origin xyz="0 0 -0.283" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.14675" upper="0.0349066" velocity="2.09104" effort="100"/>
  </joint>
  <link name="L_WRIST_Y_LINK">
    <inertial>
      <origin xyz="-0.00746639 4.7e-06 -0.187222" rpy="0 0 0"/>
      <mass value="0.217653"/>
      <inertia ixx="0.00013353" ixy="3e-08" ixz="1.088e-05" iyy="0.00016335" iyz="1.3e-07" izz="5.586e-05"/>
    </inertial>
    <visual><origin xyz="-0.00305 0.00385 -0.1884" rpy="0 0 0"/><geometry><box size="0.0741 0.0591 0.098"/></geometry><material name="joint"/></visual>
    <collision><origin xyz="-0.00305 0.00385 -0.1884" rpy="0 0 0"/><geometry><box size="0.0741 0.0591 0.098"/></geometry></collision>
  </link>
  <joint name="L_WRIST_Y" type="revolute">
    <parent link="L_ELBOW_P_LINK"/>
    <child link="L_WRIST_Y_LINK"/>
    <origin xyz="0 0 0" rpy="0.174533 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.6057" upper="1.6057" velocity="3.80007" effort="100"/>
  </joint>
  <link name="L_WRIST_R_LINK">
    <inertial>
      <origin xyz="0.0039155 3e-08 -0.0027439" rpy="0 0 0"/>
      <mass value="0.0134204"/>
      <inertia ixx="7.229999999999997e-08" ixy="-3.1180332647545135e-22" ixz="1.1159999999999997e-07" iyy="3.100000000000001e-07" iyz="1.0369887385253468e-22" izz="2.397000000000001e-07"/> <!-- made positive definite -->
    </inertial>
    <visual><origin xyz="0.01125 0.0017 -0.0924" rpy="0 0 0"/><geometry><box size="0.1133 0.0486 0.195"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="L_WRIST_R" type="revolute">
    <parent link="L_WRIST_Y_LINK"/>
    <child link="L_WRIST_R_LINK"/>
    <origin xyz="0 0 -0.222445" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.46608" upper="1.46608" velocity="3.80007" effort="100"/>
  </joint>
  <link name="L_HAND_J0_LINK">
    <inertial>
      <origin xyz="-0.033 -2.77556e-17 -0.02" rpy="0 0 0"/>
      <mass value="0.0894"/>
      <inertia ixx="3.585410060710923e-05" ixy="5.1825869087406054e-20" ixz="-5.894297257476446e-05" iyy="0.00013311999999999997" iyz="-7.690985178610838e-21" izz="9.739456010889725e-05"/> <!-- made positive definite -->
    </inertial>
    <visual><origin xyz="0.03 0 -0.0275" rpy="0 0 0"/><geometry><box size="0.02 0.0076 0.055"/></geometry><material name="body"/></visual>
  </link>
  <joint name="L_HAND_J0" type="revolute">
    <parent link="L_WRIST_R_LINK"/>
    <child link="L_HAND_J0_LINK"/>
    <origin xyz="0.025 0.0046 -0.0526" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5708" upper="0" velocity="14.6402" effort="10"/>
  </joint>
  <link name="L_HAND_J1_LINK">
    <inertial>
      <origin xyz="-0.017 0 -0.062" rpy="0 0 0"/>
      <mass value="0.3576"/>
      <inertia ixx="0.0013747131203275967" ixy="7.379775686147405e-20" ixz="-0.00037653391579175056" iyy="0.00147796" iyz="4.996298327055612e-19" izz="0.00010472159505784896"/> <!-- made positive definite -->
    </inertial>
    <visual><origin xyz="0 0 -0.04725" rpy="0 0 0"/><geometry><box size="0.05 0.0076 0.0945"/></geometry><material name="body"/></visual>
  </link>
  <joint name="L_HAND_J1" type="revolute">
    <parent link="L_WRIST_R_LINK"/>
    <child link="L_HAND_J1_LINK"/>
    <origin xyz="-0.009 0 -0.0959" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5708" upper="0.349066" velocity="16.0127" effort="10"/>
  </joint>
</robot>
