rosbag2_bagfile_information:
  version: 9
  storage_identifier: mcap
  duration:
    nanoseconds: 1998000000
  starting_time:
    nanoseconds_since_epoch: 0
  message_count: 3997
  topics_with_message_count:
  - topic_metadata:
      name: /clock
      type: rosgraph_msgs/msg/Clock
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 10
        reliability: reliable
        durability: volatile
        deadline:
          sec: 9223372036
          nsec: 854775807
        lifespan:
          sec: 9223372036
          nsec: 854775807
        liveliness: automatic
        liveliness_lease_duration:
          sec: 9223372036
          nsec: 854775807
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_692f7a66e93a3c83e71765d033b60349ba68023a8c689a79e48078bcb5c58564
    message_count: 499
  - topic_metadata:
      name: /chassis/imu
      type: sensor_msgs/msg/Imu
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 10
        reliability: reliable
        durability: volatile
        deadline:
          sec: 9223372036
          nsec: 854775807
        lifespan:
          sec: 9223372036
          nsec: 854775807
        liveliness: automatic
        liveliness_lease_duration:
          sec: 9223372036
          nsec: 854775807
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_7d9a00ff131080897a5ec7e26e315954b8eae3353c3f995c55faf71574000b5b
    message_count: 499
  - topic_metadata:
      name: /arms/joint_states
      type: sensor_msgs/msg/JointState
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 10
        reliability: reliable
        durability: volatile
        deadline:
          sec: 9223372036
          nsec: 854775807
        lifespan:
          sec: 9223372036
          nsec: 854775807
        liveliness: automatic
        liveliness_lease_duration:
          sec: 9223372036
          nsec: 854775807
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_a13ee3a330e346c9d87b5aa18d24e11690752bd33a0350f11c5882bc9179260e
    message_count: 499
  - topic_metadata:
      name: /seat/imu
      type: sensor_msgs/msg/Imu
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 1000
        reliability: reliable
        durability: volatile
        deadline:
          sec: 9223372036
          nsec: 854775807
        lifespan:
          sec: 9223372036
          nsec: 854775807
        liveliness: automatic
        liveliness_lease_duration:
          sec: 9223372036
          nsec: 854775807
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_7d9a00ff131080897a5ec7e26e315954b8eae3353c3f995c55faf71574000b5b
    message_count: 1000
  - topic_metadata:
      name: /truth/wheel_loads
      type: sensor_msgs/msg/JointState
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 1000
        reliability: reliable
        durability: volatile
        deadline:
          sec: 9223372036
          nsec: 854775807
        lifespan:
          sec: 9223372036
          nsec: 854775807
        liveliness: automatic
        liveliness_lease_duration:
          sec: 9223372036
          nsec: 854775807
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_a13ee3a330e346c9d87b5aa18d24e11690752bd33a0350f11c5882bc9179260e
    message_count: 500
  - topic_metadata:
      name: /truth/chassis_pose
      type: geometry_msgs/msg/PoseStamped
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 1000
        reliability: reliable
        durability: volatile
        deadline:
          sec: 9223372036
          nsec: 854775807
        lifespan:
          sec: 9223372036
          nsec: 854775807
        liveliness: automatic
        liveliness_lease_duration:
          sec: 9223372036
          nsec: 854775807
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_10f3786d7d40fd2b54367835614bff85d4ad3b5dab62bf8bca0cc232d73b4cd8
    message_count: 500
  - topic_metadata:
      name: /truth/static_wheel_loads
      type: sensor_msgs/msg/JointState
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 1
        reliability: reliable
        durability: transient_local
        deadline:
          sec: 9223372036
          nsec: 854775807
        lifespan:
          sec: 9223372036
          nsec: 854775807
        liveliness: automatic
        liveliness_lease_duration:
          sec: 9223372036
          nsec: 854775807
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_a13ee3a330e346c9d87b5aa18d24e11690752bd33a0350f11c5882bc9179260e
    message_count: 1
  - topic_metadata:
      name: /cylinders/damping_command
      type: sensor_msgs/msg/JointState
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 10
        reliability: reliable
        durability: volatile
        deadline:
          sec: 9223372036
          nsec: 854775807
        lifespan:
          sec: 9223372036
          nsec: 854775807
        liveliness: automatic
        liveliness_lease_duration:
          sec: 9223372036
          nsec: 854775807
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_a13ee3a330e346c9d87b5aa18d24e11690752bd33a0350f11c5882bc9179260e
    message_count: 499
  compression_format: ''
  compression_mode: ''
  relative_file_paths:
  - bag_0.mcap
  files:
  - path: bag_0.mcap
    starting_time:
      nanoseconds_since_epoch: 0
    duration:
      nanoseconds: 1998000000
    message_count: 3997
  custom_data:
    run: '{"terrain": "track", "speed_m_s": 1.0, "duration_s": 2.0, "suspension":
      "semi_active", "tire": "point", "drive": "constant_speed", "seat_signal": "specific_force",
      "metrics_from_s": 0.0, "controller": "egh"}'
    params: '{"chassis.mass_kg": {"value": 10700.0, "status": "assumed"}, "chassis.com_m":
      {"value": [0.5, 0.0, 1.5], "status": "assumed"}, "chassis.box_m": {"value":
      [9.0, 2.8, 1.6], "status": "assumed"}, "payload.mass_kg": {"value": 10000.0,
      "status": "sourced"}, "payload.capacity_kg": {"value": 14000.0, "status": "sourced"},
      "payload.com_m": {"value": [-1.6, 0.0, 2.0], "status": "assumed"}, "payload.box_m":
      {"value": [4.5, 2.4, 1.6], "status": "assumed"}, "geometry.wheel_x_m": {"value":
      [2.3, 0.0, -2.3], "status": "assumed"}, "geometry.track_width_m": {"value":
      2.3, "status": "assumed"}, "geometry.pivot_height_m": {"value": 1.05, "status":
      "assumed"}, "geometry.arm_length_m": {"value": 1.1, "status": "assumed"}, "mass.wheel_kg":
      {"value": 650.0, "status": "assumed"}, "mass.wheel_spin_inertia_kg_m2": {"value":
      150.0, "status": "assumed"}, "mass.arm_kg": {"value": 400.0, "status": "assumed"},
      "cylinder.arm_point_m": {"value": [0.5, 0.0], "status": "assumed"}, "cylinder.chassis_point_m":
      {"value": [-0.4262, 0.6972], "status": "assumed"}, "cylinder.stroke_m": {"value":
      0.4, "status": "assumed"}, "cylinder.static_stroke_fraction": {"value": 0.54,
      "status": "assumed"}, "cylinder.bore_m": {"value": 0.125, "status": "assumed"},
      "cylinder.rod_m": {"value": 0.08, "status": "assumed"}, "cylinder.pressure_max_pa":
      {"value": 28000000.0, "status": "assumed"}, "tire.radius_m": {"value": 0.66,
      "status": "assumed"}, "tire.width_m": {"value": 0.71, "status": "assumed"},
      "tire.vertical_stiffness_n_per_m": {"value": 800000.0, "status": "assumed"},
      "tire.vertical_damping_n_s_per_m": {"value": 4000.0, "status": "assumed"}, "tire.friction_coefficient":
      {"value": 0.8, "status": "assumed"}, "tire.longitudinal_slip_stiffness_n": {"value":
      350000.0, "status": "assumed"}, "tire.cornering_stiffness_n_per_rad": {"value":
      220000.0, "status": "assumed"}, "tire.relaxation_length_m": {"value": 0.3, "status":
      "assumed"}, "tire.cam_shift": {"value": 0.8, "status": "assumed"}, "tire.cam_length_per_radius":
      {"value": 1.0, "status": "assumed"}, "tire.cam_height_per_radius": {"value":
      1.0, "status": "assumed"}, "tire.cam_order": {"value": 1.8, "status": "assumed"},
      "tire.enveloping_springs": {"value": 41, "status": "assumed"}, "tire.enveloping_half_angle_rad":
      {"value": 1.0472, "status": "assumed"}, "suspension.spring_stiffness_n_per_m":
      {"value": 1000000.0, "status": "assumed"}, "suspension.damping_n_s_per_m": {"value":
      80000.0, "status": "assumed"}, "suspension.damping_min_n_s_per_m": {"value":
      5000.0, "status": "assumed"}, "suspension.damping_max_n_s_per_m": {"value":
      300000.0, "status": "assumed"}, "suspension.damper_time_constant_s": {"value":
      0.02, "status": "assumed"}, "suspension.actuator_time_constant_s": {"value":
      0.03, "status": "assumed"}, "suspension.actuator_rate_limit_n_per_s": {"value":
      2000000.0, "status": "assumed"}, "suspension.active_spring_stiffness_n_per_m":
      {"value": 500000.0, "status": "assumed"}, "suspension.active_damping_n_s_per_m":
      {"value": 20000.0, "status": "assumed"}, "bump_stop.stiffness_n_m_per_rad":
      {"value": 5000000.0, "status": "assumed"}, "bump_stop.damping_n_m_s_per_rad":
      {"value": 50000.0, "status": "assumed"}, "hub_motor.torque_max_nm": {"value":
      30000.0, "status": "assumed"}, "hub_motor.speed_gain_nm_s_per_rad": {"value":
      20000.0, "status": "assumed"}, "hub_motor.integral_gain_nm_per_rad": {"value":
      50000.0, "status": "assumed"}, "drive.speed_hold_time_constant_s": {"value":
      0.05, "status": "assumed"}, "sensors.seat_position_m": {"value": [2.6, 0.3,
      2.6], "status": "assumed"}, "sensors.chassis_imu_position_m": {"value": [0.0,
      0.0, 1.5], "status": "assumed"}, "limits.tip_roll_rad": {"value": 0.6, "status":
      "assumed"}, "limits.tip_pitch_rad": {"value": 0.6, "status": "assumed"}, "limits.unstable_speed_m_s":
      {"value": 50.0, "status": "assumed"}, "numerics.physics_step_s": {"value": 0.002,
      "status": "assumed"}, "numerics.control_steps": {"value": 2, "status": "assumed"}}'
    controller_gains: '{"sky_damping_n_s_per_m": 40000.0, "sky_stiffness_n_per_m":
      0.0, "ground_damping_n_s_per_m": 4000.0, "ground_stiffness_n_per_m": 0.0, "heave_stiffness_n_per_m":
      100000.0, "heave_damping_n_s_per_m": 50000.0, "pitch_stiffness_n_m_per_rad":
      1000000.0, "pitch_damping_n_m_s_per_rad": 800000.0, "roll_stiffness_n_m_per_rad":
      500000.0, "roll_damping_n_m_s_per_rad": 160000.0, "highpass_hz": 0.1, "force_rate_limit_n_per_s":
      2000000.0, "damping_rate_limit_n_s_per_m_per_s": 50000000.0}'
    version: 0.1.0
    static_wheel_load_n: '[34049.833124987716, 34049.833124987716, 44145.276988640784,
      44145.276988640784, 54239.88988637149, 54239.88988637149]'
    status: finished
  ros_distro: jazzy
