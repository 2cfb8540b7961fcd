<?xml version="1.0"?>
<!-- A PR2-like robot written for reachcast from the PR2's published dimensions (PR2 user manual and
     specification sheet): a 0.668 m square mobile base, a telescoping torso (0 to 0.31 m), a head,
     and a 7-DoF right arm (shoulder pan and lift, upper-arm roll, elbow flex, forearm roll, wrist
     flex and roll) with a 0.40 m upper arm, a 0.321 m forearm and a parallel gripper. Collision
     geometry is simple primitives. The root link base_footprint lies on the floor under the base
     centre; x points forward, z up. Not derived from any third-party model file. -->
<robot name="pr2_like">
  <link name="base_footprint"/>
  <link name="base_link">
    <collision>
      <origin xyz="0 0 0.125"/>
      <geometry><box size="0.668 0.668 0.25"/></geometry>
    </collision>
  </link>
  <link name="torso_lift_link">
    <collision>
      <origin xyz="-0.1 0 -0.2"/>
      <geometry><box size="0.3 0.4 0.7"/></geometry>
    </collision>
  </link>
  <link name="head_link">
    <collision>
      <geometry><sphere radius="0.14"/></geometry>
    </collision>
  </link>
  <link name="r_shoulder_pan_link">
    <collision>
      <origin xyz="0 0 -0.1"/>
      <geometry><cylinder radius="0.1" length="0.3"/></geometry>
    </collision>
  </link>
  <link name="r_shoulder_lift_link">
    <collision>
      <geometry><sphere radius="0.1"/></geometry>
    </collision>
  </link>
  <link name="r_upper_arm_roll_link"/>
  <link name="r_upper_arm_link">
    <collision>
      <origin xyz="0.22 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.075" length="0.3"/></geometry>
    </collision>
  </link>
  <link name="r_elbow_flex_link">
    <collision>
      <geometry><sphere radius="0.07"/></geometry>
    </collision>
  </link>
  <link name="r_forearm_roll_link"/>
  <link name="r_forearm_link">
    <collision>
      <origin xyz="0.16 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.055" length="0.24"/></geometry>
    </collision>
  </link>
  <link name="r_wrist_flex_link">
    <collision>
      <geometry><sphere radius="0.045"/></geometry>
    </collision>
  </link>
  <link name="r_wrist_roll_link">
    <collision>
      <origin xyz="0.09 0 0"/>
      <geometry><box size="0.14 0.1 0.05"/></geometry>
    </collision>
  </link>
  <link name="r_gripper_tool_frame"/>

  <joint name="base_footprint_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0.051"/>
  </joint>
  <joint name="torso_lift_joint" type="prismatic">
    <parent link="base_link"/>
    <child link="torso_lift_link"/>
    <origin xyz="-0.05 0 0.739675"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0" upper="0.31" effort="10000" velocity="0.013"/>
  </joint>
  <joint name="head_joint" type="fixed">
    <parent link="torso_lift_link"/>
    <child link="head_link"/>
    <origin xyz="-0.02 0 0.38"/>
  </joint>
  <joint name="r_shoulder_pan_joint" type="revolute">
    <parent link="torso_lift_link"/>
    <child link="r_shoulder_pan_link"/>
    <origin xyz="0 -0.188 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.285" upper="0.714" effort="30" velocity="2.1"/>
  </joint>
  <joint name="r_shoulder_lift_joint" type="revolute">
    <parent link="r_shoulder_pan_link"/>
    <child link="r_shoulder_lift_link"/>
    <origin xyz="0.1 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.524" upper="1.396" effort="30" velocity="2.1"/>
  </joint>
  <joint name="r_upper_arm_roll_joint" type="revolute">
    <parent link="r_shoulder_lift_link"/>
    <child link="r_upper_arm_roll_link"/>
    <origin xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.9" upper="0.8" effort="30" velocity="3.6"/>
  </joint>
  <joint name="r_upper_arm_joint" type="fixed">
    <parent link="r_upper_arm_roll_link"/>
    <child link="r_upper_arm_link"/>
  </joint>
  <joint name="r_elbow_flex_joint" type="revolute">
    <parent link="r_upper_arm_link"/>
    <child link="r_elbow_flex_link"/>
    <origin xyz="0.4 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.321" upper="0.0" effort="30" velocity="3.3"/>
  </joint>
  <joint name="r_forearm_roll_joint" type="continuous">
    <parent link="r_elbow_flex_link"/>
    <child link="r_forearm_roll_link"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="r_forearm_joint" type="fixed">
    <parent link="r_forearm_roll_link"/>
    <child link="r_forearm_link"/>
  </joint>
  <joint name="r_wrist_flex_joint" type="revolute">
    <parent link="r_forearm_link"/>
    <child link="r_wrist_flex_link"/>
    <origin xyz="0.321 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.18" upper="0.0" effort="10" velocity="3.1"/>
  </joint>
  <joint name="r_wrist_roll_joint" type="continuous">
    <parent link="r_wrist_flex_link"/>
    <child link="r_wrist_roll_link"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="r_gripper_tool_joint" type="fixed">
    <parent link="r_wrist_roll_link"/>
    <child link="r_gripper_tool_frame"/>
    <origin xyz="0.18 0 0"/>
  </joint>
</robot>
