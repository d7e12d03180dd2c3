<?xml version="1.0"?>
<!-- Written by mocaptk.robot.describe from robots/pepper/model.toml: do not edit by hand. -->
<robot name="pepper">
  <link name="base_link"/>
  <link name="Neck"/>
  <joint name="HeadYaw" type="revolute">
    <origin xyz="-0.038 0 0.1699" rpy="0 0 0"/>
    <parent link="torso"/>
    <child link="Neck"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.08567" upper="2.08567" velocity="7.34" effort="5.428"/>
  </joint>
  <link name="Head">
    <visual>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><sphere radius="0.1"/></geometry>
      <material name="mocaptk_body"><color rgba="0.82 0.84 0.88 1"/></material>
    </visual>
  </link>
  <joint name="HeadPitch" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="Neck"/>
    <child link="Head"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.706858" upper="0.637045" velocity="9.228" effort="2.666"/>
  </joint>
  <link name="Hip">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 -0.0395" rpy="3.14159265359 0 0"/>
      <geometry><cylinder radius="0.035" length="0.079"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 -0.079" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
  </link>
  <joint name="HipRoll" type="revolute">
    <origin xyz="2e-05 0 -0.139" rpy="0 0 0"/>
    <parent link="torso"/>
    <child link="Hip"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.514872" upper="0.514872" velocity="2.27" effort="10.1884"/>
  </joint>
  <link name="Pelvis">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 -0.134" rpy="3.14159265359 0 0"/>
      <geometry><cylinder radius="0.035" length="0.268"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 -0.268" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 -0.134" rpy="0 0 0"/>
      <geometry><cylinder radius="0.09" length="0.268"/></geometry>
      <material name="mocaptk_body"><color rgba="0.82 0.84 0.88 1"/></material>
    </visual>
  </link>
  <joint name="HipPitch" type="revolute">
    <origin xyz="0 0 -0.079" rpy="0 0 0"/>
    <parent link="Hip"/>
    <child link="Pelvis"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.03847" upper="1.03847" velocity="2.933" effort="19.787"/>
  </joint>
  <link name="Tibia">
    <visual>
      <origin xyz="0 0 -0.17" rpy="0 0 0"/>
      <geometry><cylinder radius="0.22" length="0.3"/></geometry>
      <material name="mocaptk_body"><color rgba="0.82 0.84 0.88 1"/></material>
    </visual>
  </link>
  <joint name="KneePitch" type="revolute">
    <origin xyz="0 0 -0.268" rpy="0 0 0"/>
    <parent link="Pelvis"/>
    <child link="Tibia"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.514872" upper="0.514872" velocity="2.93276" effort="27.702"/>
  </joint>
  <link name="torso">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="-0.019 0 0.08495" rpy="0 -0.220039576129 0"/>
      <geometry><cylinder radius="0.035" length="0.174097702455"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="-0.038 0 0.1699" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="1e-05 0 -0.0695" rpy="3.14159265359 0.000143884891093 3.14159265359"/>
      <geometry><cylinder radius="0.035" length="0.139000001439"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="2e-05 0 -0.139" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="-0.0285 0.07487 0.04341" rpy="-1.04535846349 -0.318125623217 0.184318006865"/>
      <geometry><cylinder radius="0.035" length="0.182232763245"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="-0.057 0.14974 0.08682" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="-0.0285 -0.07487 0.04341" rpy="1.04535846349 -0.318125623217 -0.184318006865"/>
      <geometry><cylinder radius="0.035" length="0.182232763245"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="-0.057 -0.14974 0.08682" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="-0.04 0 -0.02" rpy="0 0 0"/>
      <geometry><box size="0.16 0.22 0.26"/></geometry>
      <material name="mocaptk_body"><color rgba="0.82 0.84 0.88 1"/></material>
    </visual>
  </link>
  <joint name="base_link_fixedjoint" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="torso"/>
  </joint>
  <link name="LShoulder"/>
  <joint name="LShoulderPitch" type="revolute">
    <origin xyz="-0.057 0.14974 0.08682" rpy="0 0 0"/>
    <parent link="torso"/>
    <child link="LShoulder"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.08567" upper="2.08567" velocity="7.34" effort="5.428"/>
  </joint>
  <link name="LBicep">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.0906 0.0075 6.5e-05" rpy="-1.56212987711 1.48820010253 -1.47956628411"/>
      <geometry><cylinder radius="0.035" length="0.181819847376"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.1812 0.015 0.00013" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
  </link>
  <joint name="LShoulderRoll" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="LShoulder"/>
    <child link="LBicep"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.00872665" upper="1.56207" velocity="9.228" effort="2.666"/>
  </joint>
  <link name="LElbow"/>
  <joint name="LElbowYaw" type="revolute">
    <origin xyz="0.1812 0.015 0.00013" rpy="0 -0.157079 0"/>
    <parent link="LBicep"/>
    <child link="LElbow"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.08567" upper="2.08567" velocity="7.34" effort="5.428"/>
  </joint>
  <link name="LForeArm">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.075 0 0" rpy="0 1.57079632679 0"/>
      <geometry><cylinder radius="0.035" length="0.15"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
  </link>
  <joint name="LElbowRoll" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="LElbow"/>
    <child link="LForeArm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.56207" upper="-0.00872665" velocity="9.228" effort="2.666"/>
  </joint>
  <link name="l_wrist">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.0125 0 0" rpy="0 1.57079632679 0"/>
      <geometry><cylinder radius="0.035" length="0.025"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.025 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
  </link>
  <joint name="LWristYaw" type="revolute">
    <origin xyz="0.15 0 0" rpy="0 0 0"/>
    <parent link="LForeArm"/>
    <child link="l_wrist"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.82387" upper="1.82387" velocity="17.3835" effort="0.2014"/>
  </joint>
  <link name="l_gripper"/>
  <joint name="LHand" type="revolute">
    <origin xyz="0.025 0 0" rpy="0 0 0"/>
    <parent link="l_wrist"/>
    <child link="l_gripper"/>
    <axis xyz="1 0 0"/>
    <limit lower="0.02" upper="0.98" velocity="12.56" effort="0.144"/>
  </joint>
  <link name="RShoulder"/>
  <joint name="RShoulderPitch" type="revolute">
    <origin xyz="-0.057 -0.14974 0.08682" rpy="0 0 0"/>
    <parent link="torso"/>
    <child link="RShoulder"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.08567" upper="2.08567" velocity="7.34" effort="5.428"/>
  </joint>
  <link name="RBicep">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.0906 -0.0075 6.5e-05" rpy="1.56212987711 1.48820010253 1.47956628411"/>
      <geometry><cylinder radius="0.035" length="0.181819847376"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.1812 -0.015 0.00013" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
  </link>
  <joint name="RShoulderRoll" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="RShoulder"/>
    <child link="RBicep"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.56207" upper="-0.00872665" velocity="9.228" effort="2.666"/>
  </joint>
  <link name="RElbow"/>
  <joint name="RElbowYaw" type="revolute">
    <origin xyz="0.1812 -0.015 0.00013" rpy="0 -0.157079 0"/>
    <parent link="RBicep"/>
    <child link="RElbow"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.08567" upper="2.08567" velocity="7.34" effort="5.428"/>
  </joint>
  <link name="RForeArm">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.075 0 0" rpy="0 1.57079632679 0"/>
      <geometry><cylinder radius="0.035" length="0.15"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
  </link>
  <joint name="RElbowRoll" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="RElbow"/>
    <child link="RForeArm"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.00872665" upper="1.56207" velocity="9.228" effort="2.666"/>
  </joint>
  <link name="r_wrist">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.0125 0 0" rpy="0 1.57079632679 0"/>
      <geometry><cylinder radius="0.035" length="0.025"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.025 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
  </link>
  <joint name="RWristYaw" type="revolute">
    <origin xyz="0.15 0 0" rpy="0 0 0"/>
    <parent link="RForeArm"/>
    <child link="r_wrist"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.82387" upper="1.82387" velocity="17.3835" effort="0.2014"/>
  </joint>
  <link name="r_gripper"/>
  <joint name="RHand" type="revolute">
    <origin xyz="0.025 0 0" rpy="0 0 0"/>
    <parent link="r_wrist"/>
    <child link="r_gripper"/>
    <axis xyz="1 0 0"/>
    <limit lower="0.02" upper="0.98" velocity="12.56" effort="0.144"/>
  </joint>
</robot>
