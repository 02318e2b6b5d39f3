name: field
seed: 1
duration_s: 120.0
world:
  rows: 6
  row_length_m: 100.0
  row_spacing_m: 3.5
  tree_spacing_m: 1.2
  position_jitter_m: 0.05
  missing_tree_prob: 0.03
  row_curvature_m: 0.0
  trunk_radius_m: 0.06
  trunk_height_m: 0.6
  canopy_radius_m: 0.6
  canopy_height_m: 2.4
  canopy_porosity: 0.3
  headland_m: 6.0
  terrain:
    amplitude_m: 0.05
    wavelength_m: 8.0
    resolution_m: 0.15
    slope_pct: 0.0
    roughness_gd_n0_m3: 0.000256
    rut_depth_m: 0.05
    rut_width_m: 0.35
    rut_spacing_m: 1.2
  origin:
    lat_deg: 34.25
    lon_deg: 108.07
    alt_m: 450.0
  trellis:
    enabled: true
    post_spacing_m: 10.0
    post_diameter_m: 0.1
    end_post_diameter_m: 0.14
    post_height_m: 3.35
    wires: 4
    bottom_wire_m: 0.6
    top_wire_m: 3.0
    wire_diameter_m: 0.0025
  hail_net:
    poles: false
    pole_spacing_m: 20.0
    pole_diameter_m: 0.15
    pole_height_m: 3.6
  headland:
    bins: 6
    tractor: true
  foliage:
    volumetric: true
    shape: cone
    lai_m2pm2: 1.6
    lad_m2pm3: 0.0
    g_function: 0.5
    scaffold_branches_min: 4
    scaffold_branches_max: 8
    branch_low_m: 0.91
    branch_high_m: 1.37
    branch_radius_m: 0.015
    branch_angle_min_deg: 60.0
    branch_angle_max_deg: 90.0
    leader: true
  ground_cover:
    enabled: true
    height_m: 0.08
    lai_m2pm2: 4.6
    lad_m2pm3: 0.0
    g_function: 0.5
    herbicide_strip_m: 0.8
robot:
  route: serpentine
  start_row: 0
  speed_mps: 1.0
  turn_radius_m: 1.75
  mass_kg: 60.0
  physics_dt_s: 0.002
  standstill_s: 3.0
  max_accel_mps2: 0.5
  max_yaw_accel_radps2: 1.5
  max_yaw_rate_radps: 0.8
  wheel_radius_m: 0.15
  wheelbase_m: 0.55
  track_width_m: 0.7
  wheel_friction: 0.9
  max_wheel_torque_nm: 40.0
  lookahead_m: 1.2
  truth_rate_hz: 100.0
lidar:
  preset: rs_ruby_plus_128
  rate_hz: 10.0
  min_range_m: 0.4
  max_range_m: 120.0
  range_noise_sigma_m: 0.03
  dropout_prob: 0.01
  beam_divergence_rad: 0.003
  return_separation_m: 1.0
  stamp: end
  calibration:
    elevation_sigma_deg: 0.01
    azimuth_sigma_deg: 0.01
    range_bias_sigma_m: 0.01
  extrinsic_error:
    roll_deg: 0.3
    pitch_deg: -0.3
    yaw_deg: 0.5
    x_m: 0.02
    y_m: -0.01
    z_m: 0.03
  clock_offset_s: 0.0
  clock_jitter_s: 0.001
imu:
  rate_hz: 200.0
  preset: mti_630
  gyro_noise_density_dps_rthz: -1.0
  gyro_bias_instability_dph: -1.0
  accel_noise_density_ug_rthz: -1.0
  accel_bias_instability_ug: -1.0
  gyro_turn_on_bias_dps: -1.0
  accel_turn_on_bias_mg: -1.0
  scale_error_ppm: 1000.0
  misalignment_mrad: 1.75
  clock_offset_s: 0.0
  clock_jitter_s: 5e-04
  gyro_range_dps: -1.0
  accel_range_g: -1.0
gnss:
  rate_hz: 10.0
  outages: []
  elevation_mask_deg: 10.0
  canopy_loss_db: 6.0
  foliage_loss_db_per_m: 10.0
  foliage_clear_max_loss_db: 3.0
  max_tracking_loss_db: 15.0
  fixed_min_clear_sats: 7
  fixed_max_pdop: 4.0
  float_min_clear_sats: 5
  float_max_pdop: 8.0
  single_max_pdop: 20.0
  ambiguity_hold_s: 10.0
  refix_held_s: 2.0
  refix_cold_s: 30.0
  fixed:
    sigma_h_m: 0.015
    sigma_v_m: 0.03
    tau_s: 5.0
  float:
    sigma_h_m: 0.4
    sigma_v_m: 0.8
    tau_s: 20.0
  single:
    sigma_h_m: 2.0
    sigma_v_m: 4.0
    tau_s: 60.0
  multipath_sigma_m: 1.5
  multipath_tau_s: 30.0
  covariance_scale:
    fixed: 1.0
    float: 0.5
    single: 0.5
  false_fix:
    probability: 0.1
    marginal_sats: 2
    marginal_pdop: 2.5
    wavelength_m: 0.1903
    recheck_s: 30.0
  nlos:
    max_reflector_distance_m: 20.0
    reflection_amplitude: 0.5
  latency_s: 0.11
  latency_stamp: reception
wind:
  speed_mps: 3.0
  gust_mps: 1.5
  direction_deg: 90.0
  gust_length_m: 3.0
  damping_ratio: 0.15
  drag_coefficient: 0.5
  crown_mass_kg: 15.0
  wood_modulus_gpa: 9.0
fusion:
  mode: glio
  gnss_health_distance_m: 5.0
  registration_check_m: 0.5
  gnss_min_satellites: 4
  gnss_sigma_fixed_m: 0.02
  gnss_sigma_float_m: 0.3
  gnss_sigma_single_m: 1.5
  registration_sigma_m: 0.05
  gnss_sync_s: 0.06
  gnss_velocity_kappa: 0.0
  gnss_yaw_baseline_m: 5.0
  gnss_yaw_freeze_m: 40.0
  gnss_fusion: filter
  gnss_bias_tau_fixed_s: 5.0
  gnss_bias_tau_float_s: 20.0
  gnss_bias_tau_single_s: 60.0
  gnss_bias_fraction: 0.9
  gnss_latency_sigma_s: 0.1
  gnss_gate_chi2: 16.27
  gnss_adaptive_window: 50
  gnss_realign_s: 60.0
  gnss_drift_scale_max: 1000.0
  gnss_drift_scale_vertical_max: 1.0
  gnss_odometry_yaw_sigma_deg: 1.0
  registration_drift_floor_m: 0.001
  gnss_gyro_heading: true
  gnss_gravity_level: true
  gnss_level_window_s: 5.0
  gnss_level_scale_max: 1000.0
  imu_calibration_s: 3.0
  imu_max_gap_s: 0.1
  imu_max_horizontal_accel_mps2: 9.81
  gravity_mps2: 9.80665
  imu_gyro_noise_density_dps_rthz: 0.007
  imu_gyro_bias_instability_dph: 8.0
  imu_gyro_scale_error_ppm: 1000.0
  imu_accel_noise_density_ug_rthz: 60.0
  imu_accel_bias_sigma_mg: 2.0
  accel_bias_max_mps2: 5.0
  gyro_bias_max_radps: 0.5
  self_box_m: 1.0
  min_range_m: 0.5
  max_range_m: 60.0
  voxel_size_m: 0.5
  max_points_per_voxel: 20
  deskew_bin_s: 2e-04
  icp_max_iterations: 12
  icp_convergence: 1e-04
  initial_threshold_m: 0.5
  range_noise_m: 0.1
  min_correspondences: 30
  ground_plane_residual: true
  ground:
    cell_m: 1.0
    band_m: 0.15
    min_depth_m: 0.3
    step_m: 0.25
    normal_cell_m: 4.0
    max_tilt_deg: 30.0
  parallel: true
  gamma1: 4.0
  gamma2: 1.0
  gamma3: 4.5
  gamma4: 11.25
  gamma5: 2.25
  keyframe_distance_m: 5.0
  keyframe_rotation_deg: 30.0
  map_every_scan: false
faults: []
run:
  modes: [glio]
expect:
  glio:
    ate_trans_rmse_m_max: 0.3
    ate_rot_rmse_deg_max: 0.5
    row_switches_max: 0
    recovery_s_max: -1.0
    outage_max_error_m_max: -1.0
  lio:
    ate_trans_rmse_m_max: 0.25
    ate_rot_rmse_deg_max: 1.5
    row_switches_max: 0
    recovery_s_max: -1.0
    outage_max_error_m_max: -1.0
  lo:
    ate_trans_rmse_m_max: 0.2
    ate_rot_rmse_deg_max: 2.0
    row_switches_max: 1
    recovery_s_max: -1.0
    outage_max_error_m_max: -1.0
  gnss:
    ate_trans_rmse_m_max: -1.0
    ate_rot_rmse_deg_max: -1.0
    row_switches_max: -1
    recovery_s_max: -1.0
    outage_max_error_m_max: -1.0
