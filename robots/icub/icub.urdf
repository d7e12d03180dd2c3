<?xml version="1.0"?>
<!-- Written by mocaptk.robot.describe from robots/icub/model.toml: do not edit by hand. -->
<robot name="icub">
  <link name="root_link">
    <visual>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><box size="0.1 0.14 0.08"/></geometry>
      <material name="mocaptk_body"><color rgba="0.82 0.84 0.88 1"/></material>
    </visual>
  </link>
  <link name="torso_1">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.016 0 0" rpy="0 1.57079632679 0"/>
      <geometry><cylinder radius="0.025" length="0.032"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.032 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
  </link>
  <joint name="torso_pitch" type="revolute">
    <origin xyz="0 0 0" rpy="0 -1.57079632679 1.57079632679"/>
    <parent link="root_link"/>
    <child link="torso_1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.383972435439" upper="1.46607657168" velocity="1.74532925199" effort="10"/>
  </joint>
  <link name="torso_2">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 -0.00275" rpy="3.14159265359 0 0"/>
      <geometry><cylinder radius="0.025" length="0.0055"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 -0.0055" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
  </link>
  <joint name="torso_roll" type="revolute">
    <origin xyz="0.032 0 0" rpy="0 1.57079632679 -1.57079632679"/>
    <parent link="torso_1"/>
    <child link="torso_2"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.680678408278" upper="0.680678408278" velocity="1.74532925199" effort="10"/>
  </joint>
  <link name="chest">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="-0.00302361467155 0.0112842835767 -0.07165" rpy="-2.98538398969 -0.0416618495243 0.520337702956"/>
      <geometry><cylinder radius="0.025" length="0.145192283562"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="-0.00604722934311 0.0225685671535 -0.1433" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.00302361467155 0.0112842835767 -0.07165" rpy="-2.98538398969 0.0416618495243 -0.520337702956"/>
      <geometry><cylinder radius="0.025" length="0.145192283562"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.00604722934311 0.0225685671535 -0.1433" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0.0055 -0.078" rpy="0 0 0"/>
      <geometry><box size="0.16 0.1 0.2"/></geometry>
      <material name="mocaptk_body"><color rgba="0.82 0.84 0.88 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0.0055 -0.268" rpy="0 0 0"/>
      <geometry><sphere radius="0.07"/></geometry>
      <material name="mocaptk_body"><color rgba="0.82 0.84 0.88 1"/></material>
    </visual>
  </link>
  <joint name="torso_yaw" type="revolute">
    <origin xyz="0 0 -0.0055" rpy="1.57079632679 0 0"/>
    <parent link="torso_2"/>
    <child link="chest"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.02974425868" upper="1.02974425868" velocity="1.74532925199" effort="10"/>
  </joint>
  <link name="l_shoulder_1">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 0.05387" rpy="0 0 0"/>
      <geometry><cylinder radius="0.025" length="0.10774"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 0.10774" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
  </link>
  <joint name="l_shoulder_pitch" type="revolute">
    <origin xyz="-0.00604722934311 0.0225685671535 -0.1433" rpy="0 1.57079632679 -2.87979326579"/>
    <parent link="chest"/>
    <child link="l_shoulder_1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.65806278939" upper="0.0872664625997" velocity="1.74532925199" effort="10"/>
  </joint>
  <link name="l_shoulder_2"/>
  <joint name="l_shoulder_roll" type="revolute">
    <origin xyz="0 0 0.10774" rpy="0 -1.57079632679 -1.57079632679"/>
    <parent link="l_shoulder_1"/>
    <child link="l_shoulder_2"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="2.80648943721" velocity="1.74532925199" effort="10"/>
  </joint>
  <link name="l_upper_arm">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.0075 0 0.07614" rpy="0 0.0981860160434 0"/>
      <geometry><cylinder radius="0.025" length="0.153016987292"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.015 0 0.15228" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.0075 0 0.07614" rpy="0 0.0981860160434 0"/>
      <geometry><cylinder radius="0.025" length="0.153016987292"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.015 0 0.15228" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
  </link>
  <joint name="l_shoulder_yaw" type="revolute">
    <origin xyz="0 0 0" rpy="1.57079632679 -1.308996939 0"/>
    <parent link="l_shoulder_2"/>
    <child link="l_upper_arm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.645771823238" upper="1.74532925199" velocity="1.74532925199" effort="10"/>
  </joint>
  <link name="l_upper_arm_dh_frame"/>
  <joint name="l_upper_arm_dh_frame_fixed_joint" type="fixed">
    <origin xyz="0.015 0 0.15228" rpy="-1.57079632679 0 0"/>
    <parent link="l_upper_arm"/>
    <child link="l_upper_arm_dh_frame"/>
  </joint>
  <link name="l_elbow_1">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="-0.0075 0 0" rpy="0 -1.57079632679 0"/>
      <geometry><cylinder radius="0.025" length="0.015"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="-0.015 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
  </link>
  <joint name="l_elbow" type="revolute">
    <origin xyz="0.015 0 0.15228" rpy="-1.57079632679 0 0"/>
    <parent link="l_upper_arm"/>
    <child link="l_elbow_1"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0959931088597" upper="1.85004900711" velocity="1.74532925199" effort="10"/>
  </joint>
  <link name="l_forearm">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 0.06865" rpy="0 0 0"/>
      <geometry><cylinder radius="0.025" length="0.1373"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 0.1373" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 0.06865" rpy="0 0 0"/>
      <geometry><cylinder radius="0.025" length="0.1373"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 0.1373" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
  </link>
  <joint name="l_wrist_prosup" type="revolute">
    <origin xyz="-0.015 0 0" rpy="0 1.57079632679 -1.57079632679"/>
    <parent link="l_elbow_1"/>
    <child link="l_forearm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.872664625997" upper="0.872664625997" velocity="1.74532925199" effort="10"/>
  </joint>
  <link name="l_forearm_dh_frame"/>
  <joint name="l_forearm_dh_frame_fixed_joint" type="fixed">
    <origin xyz="0 0 0.1373" rpy="1.57079632679 0 0"/>
    <parent link="l_forearm"/>
    <child link="l_forearm_dh_frame"/>
  </joint>
  <link name="l_wrist_1"/>
  <joint name="l_wrist_pitch" type="revolute">
    <origin xyz="0 0 0.1373" rpy="0 -1.57079632679 1.57079632679"/>
    <parent link="l_forearm"/>
    <child link="l_wrist_1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.1344640138" upper="0.174532925199" velocity="1.74532925199" effort="10"/>
  </joint>
  <link name="l_hand">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.03125 0 -0.008" rpy="3.14159265359 1.3201786257 3.14159265359"/>
      <geometry><cylinder radius="0.025" length="0.0645155020131"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.0625 0 -0.016" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
  </link>
  <joint name="l_wrist_yaw" type="revolute">
    <origin xyz="0 0 0" rpy="1.57079632679 0 0"/>
    <parent link="l_wrist_1"/>
    <child link="l_hand"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.436332312999" upper="0.436332312999" velocity="1.74532925199" effort="10"/>
  </joint>
  <link name="l_hand_dh_frame"/>
  <joint name="l_hand_dh_frame_fixed_joint" type="fixed">
    <origin xyz="0.0625 0 -0.016" rpy="0 0 0"/>
    <parent link="l_hand"/>
    <child link="l_hand_dh_frame"/>
  </joint>
  <link name="r_shoulder_1">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 -0.05387" rpy="3.14159265359 0 0"/>
      <geometry><cylinder radius="0.025" length="0.10774"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 -0.10774" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
  </link>
  <joint name="r_shoulder_pitch" type="revolute">
    <origin xyz="0.00604722934311 0.0225685671535 -0.1433" rpy="0 1.57079632679 2.87979326579"/>
    <parent link="chest"/>
    <child link="r_shoulder_1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.65806278939" upper="0.0872664625997" velocity="1.74532925199" effort="10"/>
  </joint>
  <link name="r_shoulder_2"/>
  <joint name="r_shoulder_roll" type="revolute">
    <origin xyz="0 0 -0.10774" rpy="0 1.57079632679 -1.57079632679"/>
    <parent link="r_shoulder_1"/>
    <child link="r_shoulder_2"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="2.80648943721" velocity="1.74532925199" effort="10"/>
  </joint>
  <link name="r_upper_arm">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="-0.0075 0 -0.07614" rpy="3.14159265359 -0.0981860160434 3.14159265359"/>
      <geometry><cylinder radius="0.025" length="0.153016987292"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="-0.015 0 -0.15228" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="-0.0075 0 -0.07614" rpy="3.14159265359 -0.0981860160434 3.14159265359"/>
      <geometry><cylinder radius="0.025" length="0.153016987292"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="-0.015 0 -0.15228" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
  </link>
  <joint name="r_shoulder_yaw" type="revolute">
    <origin xyz="0 0 0" rpy="1.57079632679 -1.308996939 -3.14159265359"/>
    <parent link="r_shoulder_2"/>
    <child link="r_upper_arm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.645771823238" upper="1.74532925199" velocity="1.74532925199" effort="10"/>
  </joint>
  <link name="r_upper_arm_dh_frame"/>
  <joint name="r_upper_arm_dh_frame_fixed_joint" type="fixed">
    <origin xyz="-0.015 0 -0.15228" rpy="-1.57079632679 0 0"/>
    <parent link="r_upper_arm"/>
    <child link="r_upper_arm_dh_frame"/>
  </joint>
  <link name="r_elbow_1">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.0075 0 0" rpy="0 1.57079632679 0"/>
      <geometry><cylinder radius="0.025" length="0.015"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.015 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
  </link>
  <joint name="r_elbow" type="revolute">
    <origin xyz="-0.015 0 -0.15228" rpy="-1.57079632679 0 0"/>
    <parent link="r_upper_arm"/>
    <child link="r_elbow_1"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0959931088597" upper="1.85004900711" velocity="1.74532925199" effort="10"/>
  </joint>
  <link name="r_forearm">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 -0.06865" rpy="3.14159265359 0 0"/>
      <geometry><cylinder radius="0.025" length="0.1373"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 -0.1373" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 -0.06865" rpy="3.14159265359 0 0"/>
      <geometry><cylinder radius="0.025" length="0.1373"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 -0.1373" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
  </link>
  <joint name="r_wrist_prosup" type="revolute">
    <origin xyz="0.015 0 0" rpy="0 1.57079632679 -1.57079632679"/>
    <parent link="r_elbow_1"/>
    <child link="r_forearm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.872664625997" upper="0.872664625997" velocity="1.74532925199" effort="10"/>
  </joint>
  <link name="r_forearm_dh_frame"/>
  <joint name="r_forearm_dh_frame_fixed_joint" type="fixed">
    <origin xyz="0 0 -0.1373" rpy="1.57079632679 0 0"/>
    <parent link="r_forearm"/>
    <child link="r_forearm_dh_frame"/>
  </joint>
  <link name="r_wrist_1"/>
  <joint name="r_wrist_pitch" type="revolute">
    <origin xyz="0 0 -0.1373" rpy="0 -1.57079632679 1.57079632679"/>
    <parent link="r_forearm"/>
    <child link="r_wrist_1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.1344640138" upper="0.174532925199" velocity="1.74532925199" effort="10"/>
  </joint>
  <link name="r_hand">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.03125 0 0.008" rpy="0 1.3201786257 0"/>
      <geometry><cylinder radius="0.025" length="0.0645155020131"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.0625 0 0.016" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="mocaptk_limb"><color rgba="1 0.63 0.16 1"/></material>
    </visual>
  </link>
  <joint name="r_wrist_yaw" type="revolute">
    <origin xyz="0 0 0" rpy="-1.57079632679 0 3.14159265359"/>
    <parent link="r_wrist_1"/>
    <child link="r_hand"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.436332312999" upper="0.436332312999" velocity="1.74532925199" effort="10"/>
  </joint>
  <link name="r_hand_dh_frame"/>
  <joint name="r_hand_dh_frame_fixed_joint" type="fixed">
    <origin xyz="0.0625 0 0.016" rpy="0 0 0"/>
    <parent link="r_hand"/>
    <child link="r_hand_dh_frame"/>
  </joint>
</robot>
