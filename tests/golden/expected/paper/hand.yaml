# foldhand hand description (schema: model/hand/hand-file.md). Units are in the key names:
# mm, deg, N, N/mm (extension springs), N·mm/rad (torsion springs), N·mm (torque), µs.
schema_version: 1
name: "Folding Hand (paper default)"
# Fan-shaped folding palm: metacarpal frames, springs that open them, tendons that close them
palm:
  # l1: tendon-hole distance from the base axis; d: plate offset between adjacent layers; b: plate thickness
  hole_radius_l1_mm: 20
  layer_offset_d_mm: 5
  plate_thickness_b_mm: 3
  pulley_radius_mm: 8
  servo: palm_servo
  # side: 1 thumb side, 0 the fixed middle frame, -1 little side; hole_angle_deg is measured from +y towards the frame's own side
  frames:
    - name: thumb
      side: 1
      layer: 2
      abduction_min_deg: 0
      abduction_max_deg: 39
      hole_angle_deg: 20
    - name: index
      side: 1
      layer: 1
      abduction_min_deg: 0
      abduction_max_deg: 37
      hole_angle_deg: 15
    - name: middle
      side: 0
      layer: 0
      abduction_min_deg: 0
      abduction_max_deg: 0
      hole_angle_deg: 0
    - name: ring
      side: -1
      layer: -1
      abduction_min_deg: 0
      abduction_max_deg: 46
      hole_angle_deg: 15
    - name: little
      side: -1
      layer: -2
      abduction_min_deg: 0
      abduction_max_deg: 46
      hole_angle_deg: 20
  springs:
    - inner: middle
      outer: index
      spring:
        # by wire geometry: resolves to 78.44 N·mm/rad
        wire_diameter_mm: 0.7
        outer_diameter_mm: 4
        total_coils: 3
        free_leg_angle_deg: 60
        material: music_wire
        unloaded_angle_deg: 60
    - inner: index
      outer: thumb
      spring:
        # by wire geometry: resolves to 78.44 N·mm/rad
        wire_diameter_mm: 0.7
        outer_diameter_mm: 4
        total_coils: 3
        free_leg_angle_deg: 60
        material: music_wire
        unloaded_angle_deg: 12
    - inner: middle
      outer: ring
      spring:
        # by wire geometry: resolves to 78.44 N·mm/rad
        wire_diameter_mm: 0.7
        outer_diameter_mm: 4
        total_coils: 3
        free_leg_angle_deg: 60
        material: music_wire
        unloaded_angle_deg: 60
    - inner: ring
      outer: little
      spring:
        # by wire geometry: resolves to 78.44 N·mm/rad
        wire_diameter_mm: 0.7
        outer_diameter_mm: 4
        total_coils: 3
        free_leg_angle_deg: 60
        material: music_wire
        unloaded_angle_deg: 10
  tendons:
    - name: thumb_side
      route: [middle, index, thumb]
    - name: little_side
      route: [middle, ring, little]
# Fingers, thumb first; phalanges proximal first, one flexion joint each
fingers:
  - name: thumb
    frame: thumb
    mount:
      position_mm: [12, 25, 6]
      rpy_deg: [50, 0, -175]
    base:
      axis: [0, 0, 1]
      min_deg: -18
      max_deg: 18
      spring:
        # by wire geometry: resolves to 6 N·mm/rad
        wire_diameter_mm: 0.4
        outer_diameter_mm: 5
        total_coils: 3
        free_leg_angle_deg: 60
        material: music_wire
        unloaded_angle_deg: 0
    tendon_pulley_radius_mm: 8
    servo: thumb_servo
    sensor: thumb_tip
    phalanges:
      - length_mm: 40
        thickness_mm: 18
        width_mm: 18
        joint_min_deg: 0
        joint_max_deg: 116
        contact_at: 0.5
        tendon_moment_arm_mm: 6
        dorsal_spring:
          anchor_proximal_mm: 6
          anchor_distal_mm: 6
          bearing_radius_mm: 3
          alpha0_deg: 100
          rate_n_per_mm: 0.3
          free_length_mm: 9
      - length_mm: 32
        thickness_mm: 16
        width_mm: 17
        joint_min_deg: 0
        joint_max_deg: 111
        contact_at: 0.5
        tendon_moment_arm_mm: 5.5
        dorsal_spring:
          anchor_proximal_mm: 6
          anchor_distal_mm: 6
          bearing_radius_mm: 3
          alpha0_deg: 100
          rate_n_per_mm: 0.3
          free_length_mm: 9
      - length_mm: 28
        thickness_mm: 15
        width_mm: 16
        joint_min_deg: 0
        joint_max_deg: 106
        contact_at: 0.7
        tendon_moment_arm_mm: 5
        dorsal_spring:
          anchor_proximal_mm: 6
          anchor_distal_mm: 6
          bearing_radius_mm: 3
          alpha0_deg: 100
          rate_n_per_mm: 0.3
          free_length_mm: 9
  - name: index
    frame: index
    mount:
      position_mm: [17, 86, 0]
      rpy_deg: [0, 0, 0]
    base:
      axis: [0, 0, 1]
      min_deg: -18
      max_deg: 18
      spring:
        # by wire geometry: resolves to 6 N·mm/rad
        wire_diameter_mm: 0.4
        outer_diameter_mm: 5
        total_coils: 3
        free_leg_angle_deg: 60
        material: music_wire
        unloaded_angle_deg: 0
    tendon_pulley_radius_mm: 8
    servo: index_servo
    sensor: index_tip
    phalanges:
      - length_mm: 46
        thickness_mm: 15
        width_mm: 16
        joint_min_deg: 0
        joint_max_deg: 116
        contact_at: 0.5
        tendon_moment_arm_mm: 6
        dorsal_spring:
          anchor_proximal_mm: 6
          anchor_distal_mm: 6
          bearing_radius_mm: 3
          alpha0_deg: 100
          rate_n_per_mm: 0.3
          free_length_mm: 9
      - length_mm: 42
        thickness_mm: 14
        width_mm: 15
        joint_min_deg: 0
        joint_max_deg: 104
        contact_at: 0.7
        tendon_moment_arm_mm: 5
        dorsal_spring:
          anchor_proximal_mm: 6
          anchor_distal_mm: 6
          bearing_radius_mm: 3
          alpha0_deg: 100
          rate_n_per_mm: 0.3
          free_length_mm: 9
  - name: middle
    frame: middle
    mount:
      position_mm: [0, 88, 0]
      rpy_deg: [0, 0, 0]
    base:
      axis: [0, 0, 1]
      min_deg: -18
      max_deg: 18
      spring:
        # by wire geometry: resolves to 6 N·mm/rad
        wire_diameter_mm: 0.4
        outer_diameter_mm: 5
        total_coils: 3
        free_leg_angle_deg: 60
        material: music_wire
        unloaded_angle_deg: 0
    tendon_pulley_radius_mm: 8
    servo: middle_servo
    sensor: middle_tip
    phalanges:
      - length_mm: 48
        thickness_mm: 15
        width_mm: 16
        joint_min_deg: 0
        joint_max_deg: 116
        contact_at: 0.5
        tendon_moment_arm_mm: 6
        dorsal_spring:
          anchor_proximal_mm: 6
          anchor_distal_mm: 6
          bearing_radius_mm: 3
          alpha0_deg: 100
          rate_n_per_mm: 0.3
          free_length_mm: 9
      - length_mm: 44
        thickness_mm: 14
        width_mm: 15
        joint_min_deg: 0
        joint_max_deg: 104
        contact_at: 0.7
        tendon_moment_arm_mm: 5
        dorsal_spring:
          anchor_proximal_mm: 6
          anchor_distal_mm: 6
          bearing_radius_mm: 3
          alpha0_deg: 100
          rate_n_per_mm: 0.3
          free_length_mm: 9
  - name: ring
    frame: ring
    mount:
      position_mm: [-16, 85, 0]
      rpy_deg: [0, 0, 0]
    base:
      axis: [0, 0, 1]
      min_deg: -18
      max_deg: 18
      spring:
        # by wire geometry: resolves to 6 N·mm/rad
        wire_diameter_mm: 0.4
        outer_diameter_mm: 5
        total_coils: 3
        free_leg_angle_deg: 60
        material: music_wire
        unloaded_angle_deg: 0
    tendon_pulley_radius_mm: 8
    servo: ring_servo
    sensor: ring_tip
    phalanges:
      - length_mm: 46
        thickness_mm: 14
        width_mm: 15
        joint_min_deg: 0
        joint_max_deg: 116
        contact_at: 0.5
        tendon_moment_arm_mm: 6
        dorsal_spring:
          anchor_proximal_mm: 6
          anchor_distal_mm: 6
          bearing_radius_mm: 3
          alpha0_deg: 100
          rate_n_per_mm: 0.3
          free_length_mm: 9
      - length_mm: 42
        thickness_mm: 13
        width_mm: 14
        joint_min_deg: 0
        joint_max_deg: 104
        contact_at: 0.7
        tendon_moment_arm_mm: 5
        dorsal_spring:
          anchor_proximal_mm: 6
          anchor_distal_mm: 6
          bearing_radius_mm: 3
          alpha0_deg: 100
          rate_n_per_mm: 0.3
          free_length_mm: 9
  - name: little
    frame: little
    mount:
      position_mm: [-30.5, 78, 0]
      rpy_deg: [0, 0, 0]
    base:
      axis: [0, 0, 1]
      min_deg: -18
      max_deg: 18
      spring:
        # by wire geometry: resolves to 6 N·mm/rad
        wire_diameter_mm: 0.4
        outer_diameter_mm: 5
        total_coils: 3
        free_leg_angle_deg: 60
        material: music_wire
        unloaded_angle_deg: 0
    tendon_pulley_radius_mm: 8
    servo: little_servo
    sensor: little_tip
    phalanges:
      - length_mm: 38
        thickness_mm: 13
        width_mm: 14
        joint_min_deg: 0
        joint_max_deg: 116
        contact_at: 0.5
        tendon_moment_arm_mm: 6
        dorsal_spring:
          anchor_proximal_mm: 6
          anchor_distal_mm: 6
          bearing_radius_mm: 3
          alpha0_deg: 100
          rate_n_per_mm: 0.3
          free_length_mm: 9
      - length_mm: 34
        thickness_mm: 12
        width_mm: 13
        joint_min_deg: 0
        joint_max_deg: 104
        contact_at: 0.7
        tendon_moment_arm_mm: 5
        dorsal_spring:
          anchor_proximal_mm: 6
          anchor_distal_mm: 6
          bearing_radius_mm: 3
          alpha0_deg: 100
          rate_n_per_mm: 0.3
          free_length_mm: 9
# PWM servos: the pulse width maps linearly to travel_deg
servos:
  - name: thumb_servo
    model: HPS-0618SG
    channel: 0
    pulse_min_us: 500
    pulse_neutral_us: 1500
    pulse_max_us: 2500
    period_us: 20000
    travel_deg: 180
    direction: 1
    stall_torque_nmm: 180
  - name: index_servo
    model: HPS-0618SG
    channel: 1
    pulse_min_us: 500
    pulse_neutral_us: 1500
    pulse_max_us: 2500
    period_us: 20000
    travel_deg: 180
    direction: 1
    stall_torque_nmm: 180
  - name: middle_servo
    model: HPS-0618SG
    channel: 2
    pulse_min_us: 500
    pulse_neutral_us: 1500
    pulse_max_us: 2500
    period_us: 20000
    travel_deg: 180
    direction: 1
    stall_torque_nmm: 180
  - name: ring_servo
    model: HPS-0618SG
    channel: 3
    pulse_min_us: 500
    pulse_neutral_us: 1500
    pulse_max_us: 2500
    period_us: 20000
    travel_deg: 180
    direction: 1
    stall_torque_nmm: 180
  - name: little_servo
    model: HPS-0618SG
    channel: 4
    pulse_min_us: 500
    pulse_neutral_us: 1500
    pulse_max_us: 2500
    period_us: 20000
    travel_deg: 180
    direction: 1
    stall_torque_nmm: 180
  - name: palm_servo
    model: "KST A13-610"
    channel: 5
    pulse_min_us: 500
    pulse_neutral_us: 1500
    pulse_max_us: 2500
    period_us: 20000
    travel_deg: 180
    direction: 1
    stall_torque_nmm: 600
# Fingertip force sensors; front end V_out = -v_ref * R_F / R_S
sensors:
  - name: thumb_tip
    finger: thumb
    model: "FlexiForce A101"
    full_scale_n: 44.48
    front_end:
      v_ref_v: -1
      feedback_resistance_ohm: 10000
      adc_bits: 12
      adc_reference_v: 3.3
  - name: index_tip
    finger: index
    model: "FlexiForce A101"
    full_scale_n: 44.48
    front_end:
      v_ref_v: -1
      feedback_resistance_ohm: 10000
      adc_bits: 12
      adc_reference_v: 3.3
  - name: middle_tip
    finger: middle
    model: "FlexiForce A101"
    full_scale_n: 44.48
    front_end:
      v_ref_v: -1
      feedback_resistance_ohm: 10000
      adc_bits: 12
      adc_reference_v: 3.3
  - name: ring_tip
    finger: ring
    model: "FlexiForce A101"
    full_scale_n: 44.48
    front_end:
      v_ref_v: -1
      feedback_resistance_ohm: 10000
      adc_bits: 12
      adc_reference_v: 3.3
  - name: little_tip
    finger: little
    model: "FlexiForce A101"
    full_scale_n: 44.48
    front_end:
      v_ref_v: -1
      feedback_resistance_ohm: 10000
      adc_bits: 12
      adc_reference_v: 3.3
contact:
  friction_mu: 0.8
# Thumb force control and safety limits, as the firmware runs them
control:
  thumb_force_setpoint_n: 1.96133
  kp_deg_per_n: 0.3
  kd_deg_s_per_n: 0.001
  loop_period_ms: 10
  output_clamp_deg: 3
  max_fingertip_force_n: 20
  max_tendon_tension_n: 30
# Outer dimensions the design must fit (y, x, z)
envelope:
  length_mm: 203
  width_mm: 72
  thickness_mm: 45
