<?xml version="1.0"?>
<!-- reachcast human model: upper body and right arm, 23 planned degrees of freedom.
     Joint names and conventions follow the recordings of the T-RO 2016 user study
     (configuration CSV columns 1-12 and 17-27). Prismatic joints carry the segment
     lengths and the shoulder offset, which the marker fit estimates per frame.
     Limits here are nominal: planning uses limits derived from training data.
     Collision shapes are the body primitives of the study (radii in metres). -->
<robot name="reachcast_human23">
  <link name="base"/>
  <link name="pelvis_tx"/>
  <link name="pelvis_ty"/>
  <link name="pelvis_tz"/>
  <link name="pelvis_rx"/>
  <link name="pelvis_ry"/>
  <link name="PelvisBody">
    <collision>
      <geometry><cylinder radius="0.14" length="0.22"/></geometry>
    </collision>
  </link>
  <link name="torso_x"/>
  <link name="torso_z"/>
  <link name="torso">
    <collision>
      <origin xyz="0 0 0.2"/>
      <geometry><cylinder radius="0.17" length="0.4"/></geometry>
    </collision>
  </link>
  <link name="r_shoulder_tx"/>
  <link name="r_shoulder_ty"/>
  <link name="r_shoulder_tz"/>
  <link name="r_shoulder_y1"/>
  <link name="r_shoulder_x"/>
  <link name="rHumerus">
    <collision>
      <geometry><cylinder radius="0.053" length="0.3475"/></geometry>
    </collision>
  </link>
  <link name="r_elbow_base"/>
  <link name="r_elbow_z"/>
  <link name="r_elbow_x"/>
  <link name="rRadius">
    <collision>
      <geometry><cylinder radius="0.04" length="0.31"/></geometry>
    </collision>
  </link>
  <link name="r_wrist_base"/>
  <link name="r_wrist_z"/>
  <link name="r_wrist_x"/>
  <link name="rHand">
    <collision>
      <geometry><box size="0.07 0.10 0.025"/></geometry>
    </collision>
  </link>
  <link name="head">
    <collision>
      <geometry><sphere radius="0.13"/></geometry>
    </collision>
  </link>
  <link name="rPalm"/>
  <joint name="PelvisTransX" type="prismatic">
    <parent link="base"/>
    <child link="pelvis_tx"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" effort="100" velocity="5"/>
  </joint>
  <joint name="PelvisTransY" type="prismatic">
    <parent link="pelvis_tx"/>
    <child link="pelvis_ty"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="100" velocity="5"/>
  </joint>
  <joint name="PelvisTransZ" type="prismatic">
    <parent link="pelvis_ty"/>
    <child link="pelvis_tz"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="100" velocity="5"/>
  </joint>
  <joint name="PelvisRotX" type="continuous">
    <parent link="pelvis_tz"/>
    <child link="pelvis_rx"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="PelvisRotY" type="continuous">
    <parent link="pelvis_rx"/>
    <child link="pelvis_ry"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="PelvisRotZ" type="continuous">
    <parent link="pelvis_ry"/>
    <child link="PelvisBody"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="TorsoX" type="continuous">
    <parent link="PelvisBody"/>
    <child link="torso_x"/>
    <origin xyz="0.037432 0 0.139749" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="TorsoZ" type="continuous">
    <parent link="torso_x"/>
    <child link="torso_z"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <joint name="TorsoY" type="continuous">
    <parent link="torso_z"/>
    <child link="torso"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="rShoulderTransX" type="prismatic">
    <parent link="torso"/>
    <child link="r_shoulder_tx"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="100" velocity="5"/>
  </joint>
  <joint name="rShoulderTransY" type="prismatic">
    <parent link="r_shoulder_tx"/>
    <child link="r_shoulder_ty"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5" upper="0.5" effort="100" velocity="5"/>
  </joint>
  <joint name="rShoulderTransZ" type="prismatic">
    <parent link="r_shoulder_ty"/>
    <child link="r_shoulder_tz"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.5" upper="0.5" effort="100" velocity="5"/>
  </joint>
  <joint name="rShoulderY1" type="continuous">
    <parent link="r_shoulder_tz"/>
    <child link="r_shoulder_y1"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="rShoulderX" type="continuous">
    <parent link="r_shoulder_y1"/>
    <child link="r_shoulder_x"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="rShoulderY2" type="continuous">
    <parent link="r_shoulder_x"/>
    <child link="rHumerus"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="rArmTrans" type="prismatic">
    <parent link="rHumerus"/>
    <child link="r_elbow_base"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.5" upper="0.5" effort="100" velocity="5"/>
  </joint>
  <joint name="rElbowZ" type="continuous">
    <parent link="r_elbow_base"/>
    <child link="r_elbow_z"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="rElbowX" type="continuous">
    <parent link="r_elbow_z"/>
    <child link="r_elbow_x"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="rElbowY" type="continuous">
    <parent link="r_elbow_x"/>
    <child link="rRadius"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="rForeArmTrans" type="prismatic">
    <parent link="rRadius"/>
    <child link="r_wrist_base"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.5" upper="0.5" effort="100" velocity="5"/>
  </joint>
  <joint name="rWristZ" type="continuous">
    <parent link="r_wrist_base"/>
    <child link="r_wrist_z"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="rWristX" type="continuous">
    <parent link="r_wrist_z"/>
    <child link="r_wrist_x"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="rWristY" type="continuous">
    <parent link="r_wrist_x"/>
    <child link="rHand"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <!-- Head centre on the torso (head joints are not planned and are zero in the data). -->
  <joint name="HeadBase" type="fixed">
    <parent link="torso"/>
    <child link="head"/>
    <origin xyz="-0.013935 0 0.454217" rpy="0 0 0"/>
  </joint>
  <!-- Palm point: 0.15 m along the hand frame's -y axis from the wrist centre. -->
  <joint name="rPalm" type="fixed">
    <parent link="rHand"/>
    <child link="rPalm"/>
    <origin xyz="0 -0.15 0" rpy="0 0 0"/>
  </joint>
</robot>
