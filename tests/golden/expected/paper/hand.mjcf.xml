<!-- Folding Hand (paper default), written by foldhand (foldhand 0.5.0, hand <default>, sha256 1b07b47c6b653a2d816b5ebf12acc045152bb9298bdd401e430291df02b4a130).
     SI units, radians. Joint angles as in foldhand: <frame>_abduction = φ, <finger>_base
     = β, <finger>_jk = θ_k. Tendon <finger>_tendon: length Σ r_j θ_j, the excursion the
     finger servo pulls in. The palm: hinge palm_servo (the servo's pulley) and its actuator palm_fold;
     the frames follow it through quartic joint equalities fitted to the fold table.
     Actuator pulses (foldhand palm, hand_params.h): a flexor's ctrl is the tendon
     wound from the extended finger (pulley radius x winding angle); palm_fold's is the
     release angle from the wound, adducted end.
     Masses: solid boxes of 1240 kg/m^3 [estimate];
     actuator gains [estimate]: tendon kp 10000 N/m, palm kp 10 N·m/rad, joint damping 1e-04 N·m·s/rad. -->
<mujoco model="Folding Hand (paper default)">
  <compiler angle="radian" inertiafromgeom="true"/>
  <default>
    <geom density="1240" friction="0.8 0.005 0.0001" contype="2" conaffinity="1" rgba="0.8 0.8 0.75 1"/>
  </default>
  <worldbody>
    <body name="palm">
      <geom name="palm_box" type="box" size="0.02 0.02 0.0115" pos="0 0 0" quat="1 0 0 0"/>
      <body name="thumb_frame" pos="0 0 0" quat="1 0 0 0">
        <joint name="thumb_abduction" type="hinge" axis="0 0 -1" limited="true" range="0 0.6806784082777885" damping="1e-04"/>
        <geom name="thumb_frame_box" type="box" size="0.006 0.013865424623862048 0.0015" pos="0.006 0.0125 0.01" quat="0.9750700122217567 0 0 -0.22189743411284235"/>
        <body name="thumb_base_link" pos="0.012 0.025 0.006" quat="0.039532590434972086 0.01843434966653253 -0.4222160228000619 -0.9054451828447543">
          <joint name="thumb_base" type="hinge" axis="0 0 1" limited="true" range="-0.3141592653589793 0.3141592653589793" damping="1e-04" stiffness="0.006000000000000001" springref="0"/>
          <geom name="thumb_base_link_box" type="box" size="0.009000000000000001 0.003 0.003" pos="0 -0.003 0" quat="1 0 0 0"/>
          <body name="thumb_p1" pos="0 0 0" quat="1 0 0 0">
            <joint name="thumb_j1" type="hinge" axis="1 0 0" limited="true" range="0 2.0245819323134224" damping="1e-04" stiffness="0.0026891869911719246" springref="-0.12150507693916511"/> <!-- dorsal spring (Eq. 3) as a line: within 0.104 N·mm -->
            <geom name="thumb_p1_box" type="box" size="0.009000000000000001 0.02 0.009000000000000001" pos="0 0.02 0" quat="1 0 0 0"/>
            <body name="thumb_p2" pos="0 0.04 0" quat="1 0 0 0">
              <joint name="thumb_j2" type="hinge" axis="1 0 0" limited="true" range="0 1.9373154697137058" damping="1e-04" stiffness="0.002688174973246179" springref="-0.12186199630036944"/> <!-- dorsal spring (Eq. 3) as a line: within 0.105 N·mm -->
              <geom name="thumb_p2_box" type="box" size="0.0085 0.016 0.008" pos="0 0.016 0" quat="1 0 0 0"/>
              <body name="thumb_p3" pos="0 0.032 0" quat="1 0 0 0">
                <joint name="thumb_j3" type="hinge" axis="1 0 0" limited="true" range="0 1.8500490071139892" damping="1e-04" stiffness="0.0026872496425530234" springref="-0.12212508769114637"/> <!-- dorsal spring (Eq. 3) as a line: within 0.105 N·mm -->
                <geom name="thumb_p3_box" type="box" size="0.008 0.014 0.0075" pos="0 0.014 0" quat="1 0 0 0"/>
                <site name="thumb_pad" pos="0 0.0196 0.0075" size="0.002"/>
                <site name="thumb_tip" pos="0 0.028 0" size="0.002"/>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="index_frame" pos="0 0 0" quat="1 0 0 0">
        <joint name="index_abduction" type="hinge" axis="0 0 -1" limited="true" range="0 0.6457718232379019" damping="1e-04"/>
        <geom name="index_frame_box" type="box" size="0.006 0.04383206588788624 0.0015" pos="0.0085 0.043000000000000003 0.005" quat="0.9952429249596634 0 0 -0.09742443388459465"/>
        <body name="index_base_link" pos="0.017 0.08600000000000001 0" quat="1 0 0 0">
          <joint name="index_base" type="hinge" axis="0 0 1" limited="true" range="-0.3141592653589793 0.3141592653589793" damping="1e-04" stiffness="0.006000000000000001" springref="0"/>
          <geom name="index_base_link_box" type="box" size="0.008 0.003 0.003" pos="0 -0.003 0" quat="1 0 0 0"/>
          <body name="index_p1" pos="0 0 0" quat="1 0 0 0">
            <joint name="index_j1" type="hinge" axis="1 0 0" limited="true" range="0 2.0245819323134224" damping="1e-04" stiffness="0.0026891869911719246" springref="-0.12150507693916511"/> <!-- dorsal spring (Eq. 3) as a line: within 0.104 N·mm -->
            <geom name="index_p1_box" type="box" size="0.008 0.023 0.0075" pos="0 0.023 0" quat="1 0 0 0"/>
            <body name="index_p2" pos="0 0.046 0" quat="1 0 0 0">
              <joint name="index_j2" type="hinge" axis="1 0 0" limited="true" range="0 1.8151424220741028" damping="1e-04" stiffness="0.0026867452580734284" springref="-0.12229570721649682"/> <!-- dorsal spring (Eq. 3) as a line: within 0.106 N·mm -->
              <geom name="index_p2_box" type="box" size="0.0075 0.021 0.007" pos="0 0.021 0" quat="1 0 0 0"/>
              <site name="index_pad" pos="0 0.0294 0.007" size="0.002"/>
              <site name="index_tip" pos="0 0.042 0" size="0.002"/>
            </body>
          </body>
        </body>
      </body>
      <body name="middle_frame" pos="0 0 0" quat="1 0 0 0">
        <geom name="middle_frame_box" type="box" size="0.006 0.044 0.0015" pos="0 0.044 0" quat="1 0 0 0"/>
        <body name="middle_base_link" pos="0 0.088 0" quat="1 0 0 0">
          <joint name="middle_base" type="hinge" axis="0 0 1" limited="true" range="-0.3141592653589793 0.3141592653589793" damping="1e-04" stiffness="0.006000000000000001" springref="0"/>
          <geom name="middle_base_link_box" type="box" size="0.008 0.003 0.003" pos="0 -0.003 0" quat="1 0 0 0"/>
          <body name="middle_p1" pos="0 0 0" quat="1 0 0 0">
            <joint name="middle_j1" type="hinge" axis="1 0 0" limited="true" range="0 2.0245819323134224" damping="1e-04" stiffness="0.0026891869911719246" springref="-0.12150507693916511"/> <!-- dorsal spring (Eq. 3) as a line: within 0.104 N·mm -->
            <geom name="middle_p1_box" type="box" size="0.008 0.024 0.0075" pos="0 0.024 0" quat="1 0 0 0"/>
            <body name="middle_p2" pos="0 0.048 0" quat="1 0 0 0">
              <joint name="middle_j2" type="hinge" axis="1 0 0" limited="true" range="0 1.8151424220741028" damping="1e-04" stiffness="0.0026867452580734284" springref="-0.12229570721649682"/> <!-- dorsal spring (Eq. 3) as a line: within 0.106 N·mm -->
              <geom name="middle_p2_box" type="box" size="0.0075 0.022 0.007" pos="0 0.022 0" quat="1 0 0 0"/>
              <site name="middle_pad" pos="0 0.030799999999999998 0.007" size="0.002"/>
              <site name="middle_tip" pos="0 0.044 0" size="0.002"/>
            </body>
          </body>
        </body>
      </body>
      <body name="ring_frame" pos="0 0 0" quat="1 0 0 0">
        <joint name="ring_abduction" type="hinge" axis="0 0 1" limited="true" range="0 0.8028514559173916" damping="1e-04"/>
        <geom name="ring_frame_box" type="box" size="0.006 0.04324638713233743 0.0015" pos="-0.008 0.0425 -0.005" quat="0.9956759142241574 0 0 0.09289496129440158"/>
        <body name="ring_base_link" pos="-0.016 0.085 0" quat="1 0 0 0">
          <joint name="ring_base" type="hinge" axis="0 0 1" limited="true" range="-0.3141592653589793 0.3141592653589793" damping="1e-04" stiffness="0.006000000000000001" springref="0"/>
          <geom name="ring_base_link_box" type="box" size="0.0075 0.003 0.003" pos="0 -0.003 0" quat="1 0 0 0"/>
          <body name="ring_p1" pos="0 0 0" quat="1 0 0 0">
            <joint name="ring_j1" type="hinge" axis="1 0 0" limited="true" range="0 2.0245819323134224" damping="1e-04" stiffness="0.0026891869911719246" springref="-0.12150507693916511"/> <!-- dorsal spring (Eq. 3) as a line: within 0.104 N·mm -->
            <geom name="ring_p1_box" type="box" size="0.0075 0.023 0.007" pos="0 0.023 0" quat="1 0 0 0"/>
            <body name="ring_p2" pos="0 0.046 0" quat="1 0 0 0">
              <joint name="ring_j2" type="hinge" axis="1 0 0" limited="true" range="0 1.8151424220741028" damping="1e-04" stiffness="0.0026867452580734284" springref="-0.12229570721649682"/> <!-- dorsal spring (Eq. 3) as a line: within 0.106 N·mm -->
              <geom name="ring_p2_box" type="box" size="0.007 0.021 0.006500000000000001" pos="0 0.021 0" quat="1 0 0 0"/>
              <site name="ring_pad" pos="0 0.0294 0.006500000000000001" size="0.002"/>
              <site name="ring_tip" pos="0 0.042 0" size="0.002"/>
            </body>
          </body>
        </body>
      </body>
      <body name="little_frame" pos="0 0 0" quat="1 0 0 0">
        <joint name="little_abduction" type="hinge" axis="0 0 1" limited="true" range="0 0.8028514559173916" damping="1e-04"/>
        <geom name="little_frame_box" type="box" size="0.006 0.0418755596977521 0.0015" pos="-0.01525 0.039 -0.01" quat="0.9826827655688122 0 0 0.1852959315636231"/>
        <body name="little_base_link" pos="-0.0305 0.078 0" quat="1 0 0 0">
          <joint name="little_base" type="hinge" axis="0 0 1" limited="true" range="-0.3141592653589793 0.3141592653589793" damping="1e-04" stiffness="0.006000000000000001" springref="0"/>
          <geom name="little_base_link_box" type="box" size="0.007 0.003 0.003" pos="0 -0.003 0" quat="1 0 0 0"/>
          <body name="little_p1" pos="0 0 0" quat="1 0 0 0">
            <joint name="little_j1" type="hinge" axis="1 0 0" limited="true" range="0 2.0245819323134224" damping="1e-04" stiffness="0.0026891869911719246" springref="-0.12150507693916511"/> <!-- dorsal spring (Eq. 3) as a line: within 0.104 N·mm -->
            <geom name="little_p1_box" type="box" size="0.007 0.019 0.006500000000000001" pos="0 0.019 0" quat="1 0 0 0"/>
            <body name="little_p2" pos="0 0.038 0" quat="1 0 0 0">
              <joint name="little_j2" type="hinge" axis="1 0 0" limited="true" range="0 1.8151424220741028" damping="1e-04" stiffness="0.0026867452580734284" springref="-0.12229570721649682"/> <!-- dorsal spring (Eq. 3) as a line: within 0.106 N·mm -->
              <geom name="little_p2_box" type="box" size="0.006500000000000001 0.017 0.006" pos="0 0.017 0" quat="1 0 0 0"/>
              <site name="little_pad" pos="0 0.0238 0.006" size="0.002"/>
              <site name="little_tip" pos="0 0.034 0" size="0.002"/>
            </body>
          </body>
        </body>
      </body>
      <body name="palm_servo_pulley">
        <joint name="palm_servo" type="hinge" axis="0 0 1" limited="true" range="0 1.7098906717470013" damping="0.6" armature="0.01"/>
        <geom type="sphere" size="0.004" contype="0" conaffinity="0"/>
      </body>
    </body>
  </worldbody>
  <tendon>
    <fixed name="thumb_tendon">
      <joint joint="thumb_j1" coef="0.006"/>
      <joint joint="thumb_j2" coef="0.0055"/>
      <joint joint="thumb_j3" coef="0.005"/>
    </fixed>
    <fixed name="index_tendon">
      <joint joint="index_j1" coef="0.006"/>
      <joint joint="index_j2" coef="0.005"/>
    </fixed>
    <fixed name="middle_tendon">
      <joint joint="middle_j1" coef="0.006"/>
      <joint joint="middle_j2" coef="0.005"/>
    </fixed>
    <fixed name="ring_tendon">
      <joint joint="ring_j1" coef="0.006"/>
      <joint joint="ring_j2" coef="0.005"/>
    </fixed>
    <fixed name="little_tendon">
      <joint joint="little_j1" coef="0.006"/>
      <joint joint="little_j2" coef="0.005"/>
    </fixed>
  </tendon>
  <equality>
    <joint joint1="thumb_abduction" joint2="palm_servo" polycoef="0 0.4615408782549396 -0.12863498624552128 0.27914998097128757 -0.13195258067737967"/> <!-- fold table within 1.32 deg -->
    <joint joint1="index_abduction" joint2="palm_servo" polycoef="0 0.6667090528901337 -0.5425510421318113 0.542061842433181 -0.18926390612273108"/> <!-- fold table within 0.871 deg -->
    <joint joint1="ring_abduction" joint2="palm_servo" polycoef="0 0.6044426396830969 -0.22422411942230178 0.11100519671792769 -0.01521405732926603"/> <!-- fold table within 0.72 deg -->
    <joint joint1="little_abduction" joint2="palm_servo" polycoef="0 0.3842070119534482 0.15543578943243147 -0.08252351809086549 0.012166768343062935"/> <!-- fold table within 1.2 deg -->
  </equality>
  <actuator>
    <position name="thumb_flexor" tendon="thumb_tendon" kp="10000" ctrllimited="true" ctrlrange="0 0.03205297171287586" forcelimited="true" forcerange="0 22.5"/> <!-- servo thumb_servo: ctrl 0..0.03205297171287586 = pulse 500.0..3050.7 us -->
    <position name="index_flexor" tendon="index_tendon" kp="10000" ctrllimited="true" ctrlrange="0 0.02122320370425105" forcelimited="true" forcerange="0 22.5"/> <!-- servo index_servo: ctrl 0..0.02122320370425105 = pulse 500.0..2188.9 us -->
    <position name="middle_flexor" tendon="middle_tendon" kp="10000" ctrllimited="true" ctrlrange="0 0.02122320370425105" forcelimited="true" forcerange="0 22.5"/> <!-- servo middle_servo: ctrl 0..0.02122320370425105 = pulse 500.0..2188.9 us -->
    <position name="ring_flexor" tendon="ring_tendon" kp="10000" ctrllimited="true" ctrlrange="0 0.02122320370425105" forcelimited="true" forcerange="0 22.5"/> <!-- servo ring_servo: ctrl 0..0.02122320370425105 = pulse 500.0..2188.9 us -->
    <position name="little_flexor" tendon="little_tendon" kp="10000" ctrllimited="true" ctrlrange="0 0.02122320370425105" forcelimited="true" forcerange="0 22.5"/> <!-- servo little_servo: ctrl 0..0.02122320370425105 = pulse 500.0..2188.9 us -->
    <position name="palm_fold" joint="palm_servo" kp="10" ctrllimited="true" ctrlrange="0 1.7098906717470013"/> <!-- servo palm_servo: ctrl 0..1.7098906717470013 = pulse 2500.0..1411.4 us -->
  </actuator>
</mujoco>
