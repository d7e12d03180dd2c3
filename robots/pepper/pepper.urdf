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
  <link name="Head"/>
  <joint name="HeadPitch" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="Neck"/>
    <child link="Head"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.706858" upper="0.637045" velocity="9.228" effort="2.666"/>
  </joint>
  <link name="Hip"/>
  <joint name="HipRoll" type="revolute">
    <origin xyz="2e-05 0 -0.139" rpy="0 0 0"/>
    <parent link="torso"/>
    <child link="Hip"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.514872" upper="0.514872" velocity="2.27" effort="10.1884"/>
  </joint>
  <link name="Pelvis"/>
  <joint name="HipPitch" type="revolute">
    <origin xyz="0 0 -0.079" rpy="0 0 0"/>
    <parent link="Hip"/>
    <child link="Pelvis"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.03847" upper="1.03847" velocity="2.933" effort="19.787"/>
  </joint>
  <link name="Tibia"/>
  <joint name="KneePitch" type="revolute">
    <origin xyz="0 0 -0.268" rpy="0 0 0"/>
    <parent link="Pelvis"/>
    <child link="Tibia"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.514872" upper="0.514872" velocity="2.93276" effort="27.702"/>
  </joint>
  <link name="torso"/>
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
  <link name="LBicep"/>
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
  <link name="LForeArm"/>
  <joint name="LElbowRoll" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="LElbow"/>
    <child link="LForeArm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.56207" upper="-0.00872665" velocity="9.228" effort="2.666"/>
  </joint>
  <link name="l_wrist"/>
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
  <link name="RBicep"/>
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
  <link name="RForeArm"/>
  <joint name="RElbowRoll" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="RElbow"/>
    <child link="RForeArm"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.00872665" upper="1.56207" velocity="9.228" effort="2.666"/>
  </joint>
  <link name="r_wrist"/>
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
