<?xml version="1.0"?>
<!-- Written by mocaptk.robot.describe from robots/nao/model.toml: do not edit by hand. -->
<robot name="nao">
  <link name="base_link"/>
  <link name="Neck">
    <inertial>
      <origin xyz="-1e-05 0 -0.02742" rpy="0 0 0"/>
      <mass value="0.07842"/>
      <inertia ixx="1.60324e-05" ixy="1.57e-09" ixz="3.16276e-09" iyy="1.70394e-05" iyz="-5.295e-08" izz="5.53372e-06"/>
    </inertial>
  </link>
  <joint name="HeadYaw" type="revolute">
    <origin xyz="0 0 0.1265" rpy="0 0 0"/>
    <parent link="torso"/>
    <child link="Neck"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.08567" upper="2.08567" velocity="6.13954" effort="1.547"/>
  </joint>
  <link name="Head">
    <inertial>
      <origin xyz="-0.00112 0 0.05258" rpy="0 0 0"/>
      <mass value="0.60533"/>
      <inertia ixx="0.000957766" ixy="8.78814e-06" ixz="5.33702e-06" iyy="0.000816836" iyz="-2.99579e-05" izz="0.000984976"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
      <material name="mocaptk_body"><color rgba="0.82 0.84 0.88 1"/></material>
    </visual>
  </link>
  <joint name="HeadPitch" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="Neck"/>
    <child link="Head"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.671952" upper="0.514872" velocity="5.32605" effort="1.532"/>
  </joint>
  <link name="LPelvis">
    <inertial>
      <origin xyz="-0.00781 -0.01114 0.02661" rpy="0 0 0"/>
      <mass value="0.06981"/>
      <inertia ixx="2.3407e-05" ixy="1.07922e-06" ixz="-1.76003e-06" iyy="4.76355e-05" iyz="2.76058e-06" izz="4.97021e-05"/>
    </inertial>
  </link>
  <joint name="LHipYawPitch" type="revolute">
    <origin xyz="0 0.05 -0.085" rpy="0 0 0"/>
    <parent link="torso"/>
    <child link="LPelvis"/>
    <axis xyz="0 0.707106 -0.707106"/>
    <limit lower="-1.14529" upper="0.740718" velocity="3.29291" effort="3.348"/>
  </joint>
  <link name="LHip">
    <inertial>
      <origin xyz="-0.01549 0.00029 -0.00515" rpy="0 0 0"/>
      <mass value="0.14053"/>
      <inertia ixx="2.38445e-05" ixy="-6.53605e-07" ixz="7.12893e-06" iyy="6.08246e-05" iyz="-2.14072e-07" izz="5.43691e-05"/>
    </inertial>
  </link>
  <joint name="LHipRoll" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="LPelvis"/>
    <child link="LHip"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.379435" upper="0.79046" velocity="3.29291" effort="3.348"/>
  </joint>
  <link name="LThigh">
    <inertial>
      <origin xyz="0.00138 0.00221 -0.05373" rpy="0 0 0"/>
      <mass value="0.38968"/>
      <inertia ixx="0.000509844" ixy="2.11296e-06" ixz="5.64129e-05" iyy="0.000465358" iyz="-7.91029e-06" izz="0.000301098"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 -0.05" rpy="3.14159265359 0 0"/>
      <geometry><cylinder radius="0.02" length="0.1"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
  </link>
  <joint name="LHipPitch" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="LHip"/>
    <child link="LThigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.53589" upper="0.48398" velocity="5.06582" effort="3.023"/>
  </joint>
  <link name="LTibia">
    <inertial>
      <origin xyz="0.00453 0.00225 -0.04936" rpy="0 0 0"/>
      <mass value="0.30142"/>
      <inertia ixx="0.000446171" ixy="3.70584e-06" ixz="-3.09008e-05" iyy="0.000388084" iyz="6.01953e-06" izz="0.000185516"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 -0.05145" rpy="3.14159265359 0 0"/>
      <geometry><cylinder radius="0.02" length="0.1029"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 -0.1029" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
  </link>
  <joint name="LKneePitch" type="revolute">
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
    <parent link="LThigh"/>
    <child link="LTibia"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.0923279" upper="2.11255" velocity="5.06582" effort="3.023"/>
  </joint>
  <link name="LAnklePitch">
    <inertial>
      <origin xyz="0.00045 0.00029 0.00685" rpy="0 0 0"/>
      <mass value="0.13416"/>
      <inertia ixx="3.22034e-05" ixy="-8.83212e-09" ixz="4.27549e-06" iyy="6.7943e-05" iyz="2.84849e-07" izz="5.48269e-05"/>
    </inertial>
  </link>
  <joint name="LAnklePitch" type="revolute">
    <origin xyz="0 0 -0.1029" rpy="0 0 0"/>
    <parent link="LTibia"/>
    <child link="LAnklePitch"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.18944" upper="0.922581" velocity="5.06582" effort="3.023"/>
  </joint>
  <link name="l_ankle">
    <inertial>
      <origin xyz="0.02542 0.0033 -0.03239" rpy="0 0 0"/>
      <mass value="0.17184"/>
      <inertia ixx="8.72911e-05" ixy="8.71925e-06" ixz="-2.10563e-06" iyy="0.000353024" iyz="3.73459e-07" izz="0.000412846"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 -0.022555" rpy="3.14159265359 0 0"/>
      <geometry><cylinder radius="0.02" length="0.04511"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 -0.04511" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
  </link>
  <joint name="LAnkleRoll" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="LAnklePitch"/>
    <child link="l_ankle"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.397761" upper="0.768992" velocity="3.29291" effort="3.348"/>
  </joint>
  <link name="l_sole">
    <visual>
      <origin xyz="0.0315 0.006 0.0075" rpy="0 0 0"/>
      <geometry><box size="0.157 0.088 0.015"/></geometry>
      <material name="mocaptk_body"><color rgba="0.82 0.84 0.88 1"/></material>
    </visual>
  </link>
  <joint name="LLeg_effector_fixedjoint" type="fixed">
    <origin xyz="0 0 -0.04511" rpy="0 0 0"/>
    <parent link="l_ankle"/>
    <child link="l_sole"/>
  </joint>
  <link name="RPelvis">
    <inertial>
      <origin xyz="-0.00781 0.01114 0.02661" rpy="0 0 0"/>
      <mass value="0.06981"/>
      <inertia ixx="3.18766e-05" ixy="-1.07152e-06" ixz="-1.77295e-06" iyy="5.18361e-05" iyz="-7.00664e-06" izz="5.39657e-05"/>
    </inertial>
  </link>
  <joint name="RHipYawPitch" type="revolute">
    <origin xyz="0 -0.05 -0.085" rpy="0 0 0"/>
    <parent link="torso"/>
    <child link="RPelvis"/>
    <axis xyz="0 0.707106 0.707106"/>
    <limit lower="-1.14529" upper="0.740718" velocity="3.29291" effort="3.348"/>
  </joint>
  <link name="RHip">
    <inertial>
      <origin xyz="-0.01549 -0.00029 -0.00515" rpy="0 0 0"/>
      <mass value="0.14053"/>
      <inertia ixx="2.38475e-05" ixy="6.12085e-07" ixz="7.10235e-06" iyy="6.0824e-05" iyz="2.12392e-07" izz="5.43727e-05"/>
    </inertial>
  </link>
  <joint name="RHipRoll" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="RPelvis"/>
    <child link="RHip"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.79046" upper="0.379435" velocity="3.29291" effort="3.348"/>
  </joint>
  <link name="RThigh">
    <inertial>
      <origin xyz="0.00138 -0.00221 -0.05373" rpy="0 0 0"/>
      <mass value="0.38968"/>
      <inertia ixx="0.000510607" ixy="-2.02799e-06" ixz="5.69893e-05" iyy="0.0004665" iyz="7.09563e-06" izz="0.000301333"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 -0.05" rpy="3.14159265359 0 0"/>
      <geometry><cylinder radius="0.02" length="0.1"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
  </link>
  <joint name="RHipPitch" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="RHip"/>
    <child link="RThigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.53589" upper="0.48398" velocity="5.06582" effort="3.0226"/>
  </joint>
  <link name="RTibia">
    <inertial>
      <origin xyz="0.00453 -0.00225 -0.04936" rpy="0 0 0"/>
      <mass value="0.30142"/>
      <inertia ixx="0.000446921" ixy="-3.96872e-06" ixz="-3.94009e-05" iyy="0.000387711" iyz="-5.00034e-06" izz="0.000183741"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 -0.05145" rpy="3.14159265359 0 0"/>
      <geometry><cylinder radius="0.02" length="0.1029"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 -0.1029" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
  </link>
  <joint name="RKneePitch" type="revolute">
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
    <parent link="RThigh"/>
    <child link="RTibia"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.0923279" upper="2.11255" velocity="5.06582" effort="3.0226"/>
  </joint>
  <link name="RAnklePitch">
    <inertial>
      <origin xyz="0.00045 -0.00029 0.00685" rpy="0 0 0"/>
      <mass value="0.13416"/>
      <inertia ixx="3.22017e-05" ixy="4.68321e-08" ixz="4.28821e-06" iyy="6.79885e-05" iyz="-2.71089e-07" izz="5.48747e-05"/>
    </inertial>
  </link>
  <joint name="RAnklePitch" type="revolute">
    <origin xyz="0 0 -0.1029" rpy="0 0 0"/>
    <parent link="RTibia"/>
    <child link="RAnklePitch"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.1863" upper="0.932006" velocity="5.06582" effort="3.0226"/>
  </joint>
  <link name="r_ankle">
    <inertial>
      <origin xyz="0.02542 -0.0033 -0.03239" rpy="0 0 0"/>
      <mass value="0.17184"/>
      <inertia ixx="8.71513e-05" ixy="-8.53992e-06" ixz="-2.35184e-06" iyy="0.000352156" iyz="-4.81708e-07" izz="0.000412125"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 -0.022555" rpy="3.14159265359 0 0"/>
      <geometry><cylinder radius="0.02" length="0.04511"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 -0.04511" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
  </link>
  <joint name="RAnkleRoll" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="RAnklePitch"/>
    <child link="r_ankle"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.768992" upper="0.397761" velocity="3.29291" effort="3.348"/>
  </joint>
  <link name="r_sole">
    <visual>
      <origin xyz="0.0315 -0.006 0.0075" rpy="0 0 0"/>
      <geometry><box size="0.157 0.088 0.015"/></geometry>
      <material name="mocaptk_body"><color rgba="0.82 0.84 0.88 1"/></material>
    </visual>
  </link>
  <joint name="RLeg_effector_fixedjoint" type="fixed">
    <origin xyz="0 0 -0.04511" rpy="0 0 0"/>
    <parent link="r_ankle"/>
    <child link="r_sole"/>
  </joint>
  <link name="torso">
    <inertial>
      <origin xyz="-0.00413 0 0.04342" rpy="0 0 0"/>
      <mass value="1.04956"/>
      <inertia ixx="0.00308361" ixy="1.43116e-05" ixz="-3.30211e-05" iyy="0.0028835" iyz="-2.70793e-05" izz="0.0015924"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 0.06325" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02" length="0.1265"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 0.1265" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0.025 -0.0425" rpy="-2.60986858633 0 0"/>
      <geometry><cylinder radius="0.02" length="0.0986154146166"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0.05 -0.085" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 -0.025 -0.0425" rpy="2.60986858633 0 0"/>
      <geometry><cylinder radius="0.02" length="0.0986154146166"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 -0.05 -0.085" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0.049 0.05" rpy="-0.775297496812 0 0"/>
      <geometry><cylinder radius="0.02" length="0.140014284985"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0.098 0.1" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 -0.049 0.05" rpy="0.775297496812 0 0"/>
      <geometry><cylinder radius="0.02" length="0.140014284985"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 -0.098 0.1" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="-0.01 0 0.02" rpy="0 0 0"/>
      <geometry><box size="0.09 0.12 0.19"/></geometry>
      <material name="mocaptk_body"><color rgba="0.82 0.84 0.88 1"/></material>
    </visual>
  </link>
  <joint name="base_link_fixedjoint" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="torso"/>
  </joint>
  <link name="LShoulder">
    <inertial>
      <origin xyz="-0.00165 -0.02663 0.00014" rpy="0 0 0"/>
      <mass value="0.09304"/>
      <inertia ixx="1.83025e-05" ixy="2.06011e-06" ixz="1.88776e-09" iyy="1.39005e-05" iyz="-3.66592e-07" izz="2.01862e-05"/>
    </inertial>
  </link>
  <joint name="LShoulderPitch" type="revolute">
    <origin xyz="0 0.098 0.1" rpy="0 0 0"/>
    <parent link="torso"/>
    <child link="LShoulder"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.08567" upper="2.08567" velocity="6.13954" effort="1.329"/>
  </joint>
  <link name="LBicep">
    <inertial>
      <origin xyz="0.02455 0.00563 0.0033" rpy="0 0 0"/>
      <mass value="0.15777"/>
      <inertia ixx="8.7181e-05" ixy="-2.53381e-05" ixz="-1.4213e-05" iyy="0.000274712" iyz="4.71439e-07" izz="0.000241812"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.0525 0.0075 0" rpy="-1.57079632679 1.42889927219 -1.42889927219"/>
      <geometry><cylinder radius="0.02" length="0.106066017178"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.105 0.015 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
  </link>
  <joint name="LShoulderRoll" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="LShoulder"/>
    <child link="LBicep"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.314159" upper="1.32645" velocity="5.32605" effort="1.7835"/>
  </joint>
  <link name="LElbow">
    <inertial>
      <origin xyz="-0.02744 0 -0.00014" rpy="0 0 0"/>
      <mass value="0.06483"/>
      <inertia ixx="5.59588e-06" ixy="4.21e-09" ixz="2.92241e-07" iyy="2.66179e-05" iyz="-1.84e-09" izz="2.76294e-05"/>
    </inertial>
  </link>
  <joint name="LElbowYaw" type="revolute">
    <origin xyz="0.105 0.015 0" rpy="0 0 0"/>
    <parent link="LBicep"/>
    <child link="LElbow"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.08567" upper="2.08567" velocity="6.13954" effort="1.547"/>
  </joint>
  <link name="LForeArm">
    <inertial>
      <origin xyz="0.02556 0.00281 0.00076" rpy="0 0 0"/>
      <mass value="0.07761"/>
      <inertia ixx="2.46746e-05" ixy="3.23152e-06" ixz="1.58221e-06" iyy="3.83837e-05" iyz="1.39194e-07" izz="3.59708e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.027975 0 0" rpy="0 1.57079632679 0"/>
      <geometry><cylinder radius="0.02" length="0.05595"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.05595 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
  </link>
  <joint name="LElbowRoll" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="LElbow"/>
    <child link="LForeArm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.54462" upper="-0.0349066" velocity="5.32605" effort="1.532"/>
  </joint>
  <link name="l_wrist">
    <inertial>
      <origin xyz="0.03434 -0.00088 0.00308" rpy="0 0 0"/>
      <mass value="0.18533"/>
      <inertia ixx="6.86477e-05" ixy="1.15465e-07" ixz="-2.87254e-06" iyy="0.000135756" iyz="2.67539e-06" izz="0.000133228"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.028875 0 -0.006155" rpy="3.14159265359 1.36077936849 3.14159265359"/>
      <geometry><cylinder radius="0.02" length="0.0590474267009"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.05775 0 -0.01231" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
  </link>
  <joint name="LWristYaw" type="revolute">
    <origin xyz="0.05595 0 0" rpy="0 0 0"/>
    <parent link="LForeArm"/>
    <child link="l_wrist"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.82387" upper="1.82387" velocity="18.2209" effort="0.4075"/>
  </joint>
  <link name="l_gripper">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="2e-06"/>
      <inertia ixx="1.1e-09" ixy="0" ixz="0" iyy="1.1e-09" iyz="0" izz="1.1e-09"/>
    </inertial>
  </link>
  <joint name="LHand" type="revolute">
    <origin xyz="0.05775 0 -0.01231" rpy="0 0 0"/>
    <parent link="l_wrist"/>
    <child link="l_gripper"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1" velocity="6.1642" effort="0.292"/>
  </joint>
  <link name="RShoulder">
    <inertial>
      <origin xyz="-0.00165 0.02663 0.00014" rpy="0 0 0"/>
      <mass value="0.09304"/>
      <inertia ixx="1.83025e-05" ixy="-2.06011e-06" ixz="1.88776e-09" iyy="1.39005e-05" iyz="3.66592e-07" izz="2.01862e-05"/>
    </inertial>
  </link>
  <joint name="RShoulderPitch" type="revolute">
    <origin xyz="0 -0.098 0.1" rpy="0 0 0"/>
    <parent link="torso"/>
    <child link="RShoulder"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.08567" upper="2.08567" velocity="6.13954" effort="1.329"/>
  </joint>
  <link name="RBicep">
    <inertial>
      <origin xyz="0.02455 -0.00563 0.0033" rpy="0 0 0"/>
      <mass value="0.15777"/>
      <inertia ixx="0.000103401" ixy="5.48849e-05" ixz="-1.32643e-05" iyy="0.00027077" iyz="9.16707e-06" izz="0.000254529"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.0525 -0.0075 0" rpy="1.57079632679 1.42889927219 1.42889927219"/>
      <geometry><cylinder radius="0.02" length="0.106066017178"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.105 -0.015 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
  </link>
  <joint name="RShoulderRoll" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="RShoulder"/>
    <child link="RBicep"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.32645" upper="0.314159" velocity="5.32605" effort="1.783"/>
  </joint>
  <link name="RElbow">
    <inertial>
      <origin xyz="-0.02744 0 -0.00014" rpy="0 0 0"/>
      <mass value="0.06483"/>
      <inertia ixx="5.59588e-06" ixy="4.21e-09" ixz="2.92241e-07" iyy="2.66179e-05" iyz="-1.84e-09" izz="2.76294e-05"/>
    </inertial>
  </link>
  <joint name="RElbowYaw" type="revolute">
    <origin xyz="0.105 -0.015 0" rpy="0 0 0"/>
    <parent link="RBicep"/>
    <child link="RElbow"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.08567" upper="2.08567" velocity="6.13954" effort="1.547"/>
  </joint>
  <link name="RForeArm">
    <inertial>
      <origin xyz="0.02556 -0.00281 0.00076" rpy="0 0 0"/>
      <mass value="0.07761"/>
      <inertia ixx="2.47331e-05" ixy="-3.2418e-06" ixz="9.06451e-07" iyy="3.84719e-05" iyz="-1.38804e-07" izz="3.59319e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.027975 0 0" rpy="0 1.57079632679 0"/>
      <geometry><cylinder radius="0.02" length="0.05595"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.05595 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
  </link>
  <joint name="RElbowRoll" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="RElbow"/>
    <child link="RForeArm"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0349066" upper="1.54462" velocity="5.32605" effort="1.532"/>
  </joint>
  <link name="r_wrist">
    <inertial>
      <origin xyz="0.03434 0.00088 0.00308" rpy="0 0 0"/>
      <mass value="0.18533"/>
      <inertia ixx="6.86477e-05" ixy="1.13165e-05" ixz="-2.87254e-06" iyy="0.000135756" iyz="3.68003e-06" izz="0.000133228"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.028875 0 -0.006065" rpy="3.14159265359 1.36376267135 3.14159265359"/>
      <geometry><cylinder radius="0.02" length="0.0590101635314"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.05775 0 -0.01213" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
  </link>
  <joint name="RWristYaw" type="revolute">
    <origin xyz="0.05595 0 0" rpy="0 0 0"/>
    <parent link="RForeArm"/>
    <child link="r_wrist"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.82387" upper="1.82387" velocity="18.2209" effort="0.4075"/>
  </joint>
  <link name="r_gripper">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="2e-06"/>
      <inertia ixx="1.1e-09" ixy="0" ixz="0" iyy="1.1e-09" iyz="0" izz="1.1e-09"/>
    </inertial>
  </link>
  <joint name="RHand" type="revolute">
    <origin xyz="0.05775 0 -0.01213" rpy="0 0 0"/>
    <parent link="r_wrist"/>
    <child link="r_gripper"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1" velocity="6.1642" effort="0.292"/>
  </joint>
</robot>
