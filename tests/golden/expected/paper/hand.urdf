<?xml version="1.0"?>
<!-- Folding Hand (paper default), written by foldhand (foldhand 0.5.0, hand <default>, sha256 1b07b47c6b653a2d816b5ebf12acc045152bb9298bdd401e430291df02b4a130).
     SI units. Joint angles as in foldhand: <frame>_abduction = φ (Rz(−side·φ)),
     <finger>_base = β (compliant base), <finger>_jk = θ_k (flexion, about x).
     Not expressible in URDF, see the MJCF export: the base torsion springs, the dorsal
     springs (Eq. 3), the flexor tendons (length Σ r_j θ_j) and the palm's single servo
     (its frames' angles per servo angle: foldhand palm table). Joint effort limits from the
     servos (flexion: tendon force x moment arm; palm frames: the palm servo's stall torque;
     compliant bases 0, passive); velocity limits 10 rad/s are placeholders. Masses: solid boxes of 1240 kg/m^3 [estimate]. -->
<robot name="Folding_Hand__paper_default_">
  <link name="base_link"/>
  <joint name="base_link_to_palm" type="fixed">
    <parent link="base_link"/><child link="palm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="palm">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.045632000000000006"/><inertia ixx="8.095877333333333e-06" ixy="0" ixz="0" iyy="8.095877333333333e-06" iyz="0" izz="1.2168533333333336e-05"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.04 0.04 0.023"/></geometry></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.04 0.04 0.023"/></geometry></collision>
  </link>
  <link name="thumb_frame">
    <inertial><origin xyz="0.006 0.0125 0.01" rpy="0 0 -0.44751997515716985"/><mass value="0.0012379051104184037"/><inertia ixx="8.025751465879318e-08" ixy="0" ixz="0" iyy="1.5783290157834647e-08" iyz="0" izz="9.418394715100022e-08"/></inertial>
    <visual><origin xyz="0.006 0.0125 0.01" rpy="0 0 -0.44751997515716985"/><geometry><box size="0.012 0.027730849247724097 0.003"/></geometry></visual>
    <collision><origin xyz="0.006 0.0125 0.01" rpy="0 0 -0.44751997515716985"/><geometry><box size="0.012 0.027730849247724097 0.003"/></geometry></collision>
  </link>
  <link name="index_frame">
    <inertial><origin xyz="0.0085 0.043000000000000003 0.005" rpy="0 0 -0.1951584271166701"/><mass value="0.003913326842470484"/><inertia ixx="2.509094727163993e-06" ixy="0" ixz="0" iyy="4.9894917241498676e-08" iyz="0" izz="2.553119654141786e-06"/></inertial>
    <visual><origin xyz="0.0085 0.043000000000000003 0.005" rpy="0 0 -0.1951584271166701"/><geometry><box size="0.012 0.08766413177577248 0.003"/></geometry></visual>
    <collision><origin xyz="0.0085 0.043000000000000003 0.005" rpy="0 0 -0.1951584271166701"/><geometry><box size="0.012 0.08766413177577248 0.003"/></geometry></collision>
  </link>
  <link name="middle_frame">
    <inertial><origin xyz="0 0.044 0" rpy="0 0 0"/><mass value="0.00392832"/><inertia ixx="2.5380220799999997e-06" ixy="0" ixz="0" iyy="5.008608e-08" iyz="0" izz="2.5822156799999997e-06"/></inertial>
    <visual><origin xyz="0 0.044 0" rpy="0 0 0"/><geometry><box size="0.012 0.088 0.003"/></geometry></visual>
    <collision><origin xyz="0 0.044 0" rpy="0 0 0"/><geometry><box size="0.012 0.088 0.003"/></geometry></collision>
  </link>
  <link name="ring_frame">
    <inertial><origin xyz="-0.008 0.0425 -0.005" rpy="0 0 0.1860581771490038"/><mass value="0.0038610374431750864"/><inertia ixx="2.409930870781784e-06" ixy="0" ixz="0" iyy="4.922822740048235e-08" iyz="0" izz="2.4533675420175034e-06"/></inertial>
    <visual><origin xyz="-0.008 0.0425 -0.005" rpy="0 0 0.1860581771490038"/><geometry><box size="0.012 0.08649277426467486 0.003"/></geometry></visual>
    <collision><origin xyz="-0.008 0.0425 -0.005" rpy="0 0 0.1860581771490038"/><geometry><box size="0.012 0.08649277426467486 0.003"/></geometry></collision>
  </link>
  <link name="little_frame">
    <inertial><origin xyz="-0.01525 0.039 -0.01" rpy="0 0 0.37274600075086506"/><mass value="0.0037386499698153076"/><inertia ixx="2.1881227833754465e-06" ixy="0" ixz="0" iyy="4.766778711514518e-08" iyz="0" izz="2.230182595535869e-06"/></inertial>
    <visual><origin xyz="-0.01525 0.039 -0.01" rpy="0 0 0.37274600075086506"/><geometry><box size="0.012 0.0837511193955042 0.003"/></geometry></visual>
    <collision><origin xyz="-0.01525 0.039 -0.01" rpy="0 0 0.37274600075086506"/><geometry><box size="0.012 0.0837511193955042 0.003"/></geometry></collision>
  </link>
  <link name="thumb_base_link">
    <inertial><origin xyz="0 -0.003 0" rpy="0 0 0"/><mass value="0.0008035200000000003"/><inertia ixx="4.821120000000002e-09" ixy="0" ixz="0" iyy="2.4105600000000012e-08" iyz="0" izz="2.4105600000000012e-08"/></inertial>
    <visual><origin xyz="0 -0.003 0" rpy="0 0 0"/><geometry><box size="0.018000000000000002 0.006 0.006"/></geometry></visual>
    <collision><origin xyz="0 -0.003 0" rpy="0 0 0"/><geometry><box size="0.018000000000000002 0.006 0.006"/></geometry></collision>
  </link>
  <link name="thumb_p1">
    <inertial><origin xyz="0 0.02 0" rpy="0 0 0"/><mass value="0.016070400000000006"/><inertia ixx="2.576620800000001e-06" ixy="0" ixz="0" iyy="8.678016000000005e-07" iyz="0" izz="2.576620800000001e-06"/></inertial>
    <visual><origin xyz="0 0.02 0" rpy="0 0 0"/><geometry><box size="0.018000000000000002 0.04 0.018000000000000002"/></geometry></visual>
    <collision><origin xyz="0 0.02 0" rpy="0 0 0"/><geometry><box size="0.018000000000000002 0.04 0.018000000000000002"/></geometry></collision>
  </link>
  <link name="thumb_p2">
    <inertial><origin xyz="0 0.016 0" rpy="0 0 0"/><mass value="0.01079296"/><inertia ixx="1.1512490666666666e-06" ixy="0" ixz="0" iyy="4.901802666666668e-07" iyz="0" izz="1.1809297066666668e-06"/></inertial>
    <visual><origin xyz="0 0.016 0" rpy="0 0 0"/><geometry><box size="0.017 0.032 0.016"/></geometry></visual>
    <collision><origin xyz="0 0.016 0" rpy="0 0 0"/><geometry><box size="0.017 0.032 0.016"/></geometry></collision>
  </link>
  <link name="thumb_p3">
    <inertial><origin xyz="0 0.014 0" rpy="0 0 0"/><mass value="0.0083328"/><inertia ixx="7.006496e-07" ixy="0" ixz="0" iyy="3.340064e-07" iyz="0" izz="7.22176e-07"/></inertial>
    <visual><origin xyz="0 0.014 0" rpy="0 0 0"/><geometry><box size="0.016 0.028 0.015"/></geometry></visual>
    <collision><origin xyz="0 0.014 0" rpy="0 0 0"/><geometry><box size="0.016 0.028 0.015"/></geometry></collision>
  </link>
  <link name="index_base_link">
    <inertial><origin xyz="0 -0.003 0" rpy="0 0 0"/><mass value="0.0007142400000000001"/><inertia ixx="4.2854400000000005e-09" ixy="0" ixz="0" iyy="1.7379840000000003e-08" iyz="0" izz="1.7379840000000003e-08"/></inertial>
    <visual><origin xyz="0 -0.003 0" rpy="0 0 0"/><geometry><box size="0.016 0.006 0.006"/></geometry></visual>
    <collision><origin xyz="0 -0.003 0" rpy="0 0 0"/><geometry><box size="0.016 0.006 0.006"/></geometry></collision>
  </link>
  <link name="index_p1">
    <inertial><origin xyz="0 0.023 0" rpy="0 0 0"/><mass value="0.0136896"/><inertia ixx="2.6706127999999997e-06" ixy="0" ixz="0" iyy="5.487248e-07" iyz="0" izz="2.7059776e-06"/></inertial>
    <visual><origin xyz="0 0.023 0" rpy="0 0 0"/><geometry><box size="0.016 0.046 0.015"/></geometry></visual>
    <collision><origin xyz="0 0.023 0" rpy="0 0 0"/><geometry><box size="0.016 0.046 0.015"/></geometry></collision>
  </link>
  <link name="index_p2">
    <inertial><origin xyz="0 0.021 0" rpy="0 0 0"/><mass value="0.0109368"/><inertia ixx="1.7863440000000003e-06" ixy="0" ixz="0" iyy="3.836994000000001e-07" iyz="0" izz="1.8127746000000004e-06"/></inertial>
    <visual><origin xyz="0 0.021 0" rpy="0 0 0"/><geometry><box size="0.015 0.042 0.014"/></geometry></visual>
    <collision><origin xyz="0 0.021 0" rpy="0 0 0"/><geometry><box size="0.015 0.042 0.014"/></geometry></collision>
  </link>
  <link name="middle_base_link">
    <inertial><origin xyz="0 -0.003 0" rpy="0 0 0"/><mass value="0.0007142400000000001"/><inertia ixx="4.2854400000000005e-09" ixy="0" ixz="0" iyy="1.7379840000000003e-08" iyz="0" izz="1.7379840000000003e-08"/></inertial>
    <visual><origin xyz="0 -0.003 0" rpy="0 0 0"/><geometry><box size="0.016 0.006 0.006"/></geometry></visual>
    <collision><origin xyz="0 -0.003 0" rpy="0 0 0"/><geometry><box size="0.016 0.006 0.006"/></geometry></collision>
  </link>
  <link name="middle_p1">
    <inertial><origin xyz="0 0.024 0" rpy="0 0 0"/><mass value="0.0142848"/><inertia ixx="3.0105216000000002e-06" ixy="0" ixz="0" iyy="5.725824e-07" iyz="0" izz="3.0474240000000005e-06"/></inertial>
    <visual><origin xyz="0 0.024 0" rpy="0 0 0"/><geometry><box size="0.016 0.048 0.015"/></geometry></visual>
    <collision><origin xyz="0 0.024 0" rpy="0 0 0"/><geometry><box size="0.016 0.048 0.015"/></geometry></collision>
  </link>
  <link name="middle_p2">
    <inertial><origin xyz="0 0.022 0" rpy="0 0 0"/><mass value="0.011457599999999998"/><inertia ixx="2.0356335999999995e-06" ixy="0" ixz="0" iyy="4.019708e-07" iyz="0" izz="2.0633227999999995e-06"/></inertial>
    <visual><origin xyz="0 0.022 0" rpy="0 0 0"/><geometry><box size="0.015 0.044 0.014"/></geometry></visual>
    <collision><origin xyz="0 0.022 0" rpy="0 0 0"/><geometry><box size="0.015 0.044 0.014"/></geometry></collision>
  </link>
  <link name="ring_base_link">
    <inertial><origin xyz="0 -0.003 0" rpy="0 0 0"/><mass value="0.0006696"/><inertia ixx="4.0176e-09" ixy="0" ixz="0" iyy="1.45638e-08" iyz="0" izz="1.45638e-08"/></inertial>
    <visual><origin xyz="0 -0.003 0" rpy="0 0 0"/><geometry><box size="0.015 0.006 0.006"/></geometry></visual>
    <collision><origin xyz="0 -0.003 0" rpy="0 0 0"/><geometry><box size="0.015 0.006 0.006"/></geometry></collision>
  </link>
  <link name="ring_p1">
    <inertial><origin xyz="0 0.023 0" rpy="0 0 0"/><mass value="0.011978399999999998"/><inertia ixx="2.3078383999999997e-06" ixy="0" ixz="0" iyy="4.202422e-07" iyz="0" izz="2.3367861999999993e-06"/></inertial>
    <visual><origin xyz="0 0.023 0" rpy="0 0 0"/><geometry><box size="0.015 0.046 0.014"/></geometry></visual>
    <collision><origin xyz="0 0.023 0" rpy="0 0 0"/><geometry><box size="0.015 0.046 0.014"/></geometry></collision>
  </link>
  <link name="ring_p2">
    <inertial><origin xyz="0 0.021 0" rpy="0 0 0"/><mass value="0.00947856"/><inertia ixx="1.5268380400000003e-06" ixy="0" ixz="0" iyy="2.883062000000001e-07" iyz="0" izz="1.5481648000000005e-06"/></inertial>
    <visual><origin xyz="0 0.021 0" rpy="0 0 0"/><geometry><box size="0.014 0.042 0.013000000000000001"/></geometry></visual>
    <collision><origin xyz="0 0.021 0" rpy="0 0 0"/><geometry><box size="0.014 0.042 0.013000000000000001"/></geometry></collision>
  </link>
  <link name="little_base_link">
    <inertial><origin xyz="0 -0.003 0" rpy="0 0 0"/><mass value="0.00062496"/><inertia ixx="3.74976e-09" ixy="0" ixz="0" iyy="1.2082560000000002e-08" iyz="0" izz="1.2082560000000002e-08"/></inertial>
    <visual><origin xyz="0 -0.003 0" rpy="0 0 0"/><geometry><box size="0.014 0.006 0.006"/></geometry></visual>
    <collision><origin xyz="0 -0.003 0" rpy="0 0 0"/><geometry><box size="0.014 0.006 0.006"/></geometry></collision>
  </link>
  <link name="little_p1">
    <inertial><origin xyz="0 0.019 0" rpy="0 0 0"/><mass value="0.00857584"/><inertia ixx="1.1527358266666665e-06" ixy="0" ixz="0" iyy="2.608484666666667e-07" iyz="0" izz="1.1720314666666666e-06"/></inertial>
    <visual><origin xyz="0 0.019 0" rpy="0 0 0"/><geometry><box size="0.014 0.038 0.013000000000000001"/></geometry></visual>
    <collision><origin xyz="0 0.019 0" rpy="0 0 0"/><geometry><box size="0.014 0.038 0.013000000000000001"/></geometry></collision>
  </link>
  <link name="little_p2">
    <inertial><origin xyz="0 0.017 0" rpy="0 0 0"/><mass value="0.0065769600000000015"/><inertia ixx="7.125040000000003e-07" ixy="0" ixz="0" iyy="1.7154904000000006e-07" iyz="0" izz="7.262060000000003e-07"/></inertial>
    <visual><origin xyz="0 0.017 0" rpy="0 0 0"/><geometry><box size="0.013000000000000001 0.034 0.012"/></geometry></visual>
    <collision><origin xyz="0 0.017 0" rpy="0 0 0"/><geometry><box size="0.013000000000000001 0.034 0.012"/></geometry></collision>
  </link>
  <link name="thumb_pad"/>
  <link name="thumb_tip"/>
  <link name="index_pad"/>
  <link name="index_tip"/>
  <link name="middle_pad"/>
  <link name="middle_tip"/>
  <link name="ring_pad"/>
  <link name="ring_tip"/>
  <link name="little_pad"/>
  <link name="little_tip"/>
  <joint name="thumb_abduction" type="revolute">
    <parent link="palm"/><child link="thumb_frame"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="0.6806784082777885" effort="0.6" velocity="10"/>
  </joint>
  <joint name="index_abduction" type="revolute">
    <parent link="palm"/><child link="index_frame"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="0.6457718232379019" effort="0.6" velocity="10"/>
  </joint>
  <joint name="middle_abduction" type="fixed">
    <parent link="palm"/><child link="middle_frame"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="ring_abduction" type="revolute">
    <parent link="palm"/><child link="ring_frame"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.8028514559173916" effort="0.6" velocity="10"/>
  </joint>
  <joint name="little_abduction" type="revolute">
    <parent link="palm"/><child link="little_frame"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.8028514559173916" effort="0.6" velocity="10"/>
  </joint>
  <joint name="thumb_base" type="revolute">
    <parent link="thumb_frame"/><child link="thumb_base_link"/>
    <origin xyz="0.012 0.025 0.006" rpy="0.8726646259971648 0 -3.0543261909900767"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.3141592653589793" upper="0.3141592653589793" effort="0" velocity="10"/>
  </joint>
  <joint name="thumb_j1" type="revolute">
    <parent link="thumb_base_link"/><child link="thumb_p1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="2.0245819323134224" effort="0.135" velocity="10"/>
  </joint>
  <joint name="thumb_j2" type="revolute">
    <parent link="thumb_p1"/><child link="thumb_p2"/>
    <origin xyz="0 0.04 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.9373154697137058" effort="0.12375" velocity="10"/>
  </joint>
  <joint name="thumb_j3" type="revolute">
    <parent link="thumb_p2"/><child link="thumb_p3"/>
    <origin xyz="0 0.032 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.8500490071139892" effort="0.1125" velocity="10"/>
  </joint>
  <joint name="index_base" type="revolute">
    <parent link="index_frame"/><child link="index_base_link"/>
    <origin xyz="0.017 0.08600000000000001 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.3141592653589793" upper="0.3141592653589793" effort="0" velocity="10"/>
  </joint>
  <joint name="index_j1" type="revolute">
    <parent link="index_base_link"/><child link="index_p1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="2.0245819323134224" effort="0.135" velocity="10"/>
  </joint>
  <joint name="index_j2" type="revolute">
    <parent link="index_p1"/><child link="index_p2"/>
    <origin xyz="0 0.046 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.8151424220741028" effort="0.1125" velocity="10"/>
  </joint>
  <joint name="middle_base" type="revolute">
    <parent link="middle_frame"/><child link="middle_base_link"/>
    <origin xyz="0 0.088 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.3141592653589793" upper="0.3141592653589793" effort="0" velocity="10"/>
  </joint>
  <joint name="middle_j1" type="revolute">
    <parent link="middle_base_link"/><child link="middle_p1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="2.0245819323134224" effort="0.135" velocity="10"/>
  </joint>
  <joint name="middle_j2" type="revolute">
    <parent link="middle_p1"/><child link="middle_p2"/>
    <origin xyz="0 0.048 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.8151424220741028" effort="0.1125" velocity="10"/>
  </joint>
  <joint name="ring_base" type="revolute">
    <parent link="ring_frame"/><child link="ring_base_link"/>
    <origin xyz="-0.016 0.085 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.3141592653589793" upper="0.3141592653589793" effort="0" velocity="10"/>
  </joint>
  <joint name="ring_j1" type="revolute">
    <parent link="ring_base_link"/><child link="ring_p1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="2.0245819323134224" effort="0.135" velocity="10"/>
  </joint>
  <joint name="ring_j2" type="revolute">
    <parent link="ring_p1"/><child link="ring_p2"/>
    <origin xyz="0 0.046 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.8151424220741028" effort="0.1125" velocity="10"/>
  </joint>
  <joint name="little_base" type="revolute">
    <parent link="little_frame"/><child link="little_base_link"/>
    <origin xyz="-0.0305 0.078 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.3141592653589793" upper="0.3141592653589793" effort="0" velocity="10"/>
  </joint>
  <joint name="little_j1" type="revolute">
    <parent link="little_base_link"/><child link="little_p1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="2.0245819323134224" effort="0.135" velocity="10"/>
  </joint>
  <joint name="little_j2" type="revolute">
    <parent link="little_p1"/><child link="little_p2"/>
    <origin xyz="0 0.038 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.8151424220741028" effort="0.1125" velocity="10"/>
  </joint>
  <joint name="thumb_pad_joint" type="fixed">
    <parent link="thumb_p3"/><child link="thumb_pad"/>
    <origin xyz="0 0.0196 0.0075" rpy="0 0 0"/>
  </joint>
  <joint name="thumb_tip_joint" type="fixed">
    <parent link="thumb_p3"/><child link="thumb_tip"/>
    <origin xyz="0 0.028 0" rpy="0 0 0"/>
  </joint>
  <joint name="index_pad_joint" type="fixed">
    <parent link="index_p2"/><child link="index_pad"/>
    <origin xyz="0 0.0294 0.007" rpy="0 0 0"/>
  </joint>
  <joint name="index_tip_joint" type="fixed">
    <parent link="index_p2"/><child link="index_tip"/>
    <origin xyz="0 0.042 0" rpy="0 0 0"/>
  </joint>
  <joint name="middle_pad_joint" type="fixed">
    <parent link="middle_p2"/><child link="middle_pad"/>
    <origin xyz="0 0.030799999999999998 0.007" rpy="0 0 0"/>
  </joint>
  <joint name="middle_tip_joint" type="fixed">
    <parent link="middle_p2"/><child link="middle_tip"/>
    <origin xyz="0 0.044 0" rpy="0 0 0"/>
  </joint>
  <joint name="ring_pad_joint" type="fixed">
    <parent link="ring_p2"/><child link="ring_pad"/>
    <origin xyz="0 0.0294 0.006500000000000001" rpy="0 0 0"/>
  </joint>
  <joint name="ring_tip_joint" type="fixed">
    <parent link="ring_p2"/><child link="ring_tip"/>
    <origin xyz="0 0.042 0" rpy="0 0 0"/>
  </joint>
  <joint name="little_pad_joint" type="fixed">
    <parent link="little_p2"/><child link="little_pad"/>
    <origin xyz="0 0.0238 0.006" rpy="0 0 0"/>
  </joint>
  <joint name="little_tip_joint" type="fixed">
    <parent link="little_p2"/><child link="little_tip"/>
    <origin xyz="0 0.034 0" rpy="0 0 0"/>
  </joint>
</robot>
