# field: the paper's setting (6 rows x 100 m tall-spindle apple, 3.5 m rows, RS-Ruby Plus 128,
# full leaf) with every realism effect on at a typical magnitude. Each value carries its source;
# "assumption" marks values with no published figure (see docs/realism.md and the key's comment
# in its config header). No value was tuned to reach an accuracy figure.
# 120 s drive the first lane (100 m) and enter the headland turn.
name: field
seed: 1
duration_s: 120.0
world:
  rows: 6
  row_length_m: 100.0
  row_spacing_m: 3.5           # paper, sec. 3
  tree_spacing_m: 1.2          # tall spindle 0.91-1.22 m in the row (Robinson, Good Fruit Grower)
  foliage:
    volumetric: true           # crowns as leaf volumes (Beer-Lambert)
    shape: cone                # the tall spindle's conical crown
    lai_m2pm2: 1.6             # orchard LAI 1.2-2.0 (Agronomy 2020 10:689); LAD derived from it
    g_function: 0.5            # spherical leaf angles (no measured apple G)
  ground_cover:
    enabled: true              # mown grass alleys, bare herbicide strips 0.8 m (USU)
    height_m: 0.08             # assumption: 2-10 cm cutting heights of ryegrass swards
  terrain:
    resolution_m: 0.15         # resolves the ISO 8608 band up to 2.83 cycles/m (Nyquist 3.3)
    roughness_gd_n0_m3: 256.0e-6  # ISO 8608 class C mean; assumption: a mown alley on compacted
                                  # soil, rougher than pavement (classes A-B, Mucka 2018)
    rut_depth_m: 0.05          # assumption: half the 100 mm furrows of controlled traffic (OptiSurface)
    rut_width_m: 0.35          # assumption: a narrow orchard tractor's tyre
    rut_spacing_m: 1.2         # assumption: a narrow orchard tractor's track
  trellis:
    enabled: true              # line posts every 10 m (Kuhn: 9.8-10.7 m), 4 wires 0.6-3.0 m
  headland:
    bins: 6                    # standard 47 x 47 in bins at the headland ends
    tractor: true
robot:
  route: serpentine
  start_row: 0
  speed_mps: 1.0
wind:
  speed_mps: 3.0               # Beaufort 2 (light breeze, 1.6-3.3 m/s); in-orchard wind is lower
                               # than the open field (Yumnam & Khot, WSU)
  gust_mps: 1.5                # assumption: canopy turbulence intensity ~0.5 (Finnigan 2000,
                               # qualitative: sigma_u not small relative to the mean)
lidar:
  preset: rs_ruby_plus_128
  rate_hz: 10.0
  range_noise_sigma_m: 0.03    # Ouster OS1 1.5-10 cm by SNR; VLP-16 3 cm (Ruby Plus: none found)
  beam_divergence_rad: 0.003   # Velodyne VLS-128 3.0 mrad horizontal (Ruby Plus: none found)
  calibration:
    elevation_sigma_deg: 0.01  # Ouster OS1 angular sampling accuracy +-0.01 deg
    azimuth_sigma_deg: 0.01
    range_bias_sigma_m: 0.01   # assumption: "zero bias for Lambertian targets" (OS1), 1 cm residual
  extrinsic_error:             # assumption: well inside targetless-calibration residuals
    roll_deg: 0.3              # (< 0.04 rad, < 0.1 m, Jiao et al. 2019)
    pitch_deg: -0.3
    yaw_deg: 0.5
    x_m: 0.02
    y_m: -0.01
    z_m: 0.03
  clock_jitter_s: 0.001        # host-stamped sensor messages ~1 ms (ouster-ros #34)
imu:
  preset: mti_630
  misalignment_mrad: 1.75      # ADIS16475 +-0.1 deg axis-to-axis after factory calibration
  scale_error_ppm: 1000.0      # assumption: 0.1 %, the MTi-1 class non-linearity (0.1 %FS)
  clock_jitter_s: 0.0005       # host-stamped USB IMU: 190-210 Hz at 200 Hz (ethzasl_xsens_driver #52)
gnss:
  rate_hz: 10.0
  elevation_mask_deg: 10.0
  latency_s: 0.11              # PX4 EKF2_GPS_DELAY, "conservative"; stamped at reception
  covariance_scale:            # assumption: the receiver claims half its true error under canopy
    float: 0.5                 # (Cateanu & Moroianu 2024: 2.03 m RMSE with PDOP-led precision)
    single: 0.5
  false_fix:
    probability: 0.1           # assumption: per refix with marginal geometry (Hou et al. 2016)
  nlos:
    max_reflector_distance_m: 20.0  # reflections off trunks and crowns (Groves 2013, ch. 10)
fusion:
  # The rig is calibrated targetless (lidar.extrinsic_error above): the filter estimates the
  # track rotation that calibration error leaves, with a prior of 1 deg per axis, about 2 sigma
  # of the < 0.04 rad residuals of Jiao et al. 2019 (fusion/config.h).
  gnss_odometry_yaw_sigma_deg: 1.0
run:
  modes: [glio, lio, lo, gnss]
expect:                        # test bounds ~2.5x the seed-1 result (glio 0.063 m, lio 0.030 m,
                               # lo 0.040 m), not targets: the effects are not tuned to them
  # glio: the anchored ATE (its headline), 0.103 m / 0.190 deg at seed 1 with gnss_fusion:
  # filter (lio 0.724 m / 0.248 deg anchored; gnss 0.248 m). The LiDAR mount error conjugates the
  # registered poses: the track turns by 0.49 deg and sinks by 0.33 deg while the heading stays;
  # the GNSS filter's track rotation, estimated from straight windows of the track (the
  # non-holonomic constraint), takes it back (fusion/gnss_filter.h; held as registered, T_W_G
  # fits the turned track and glio gets 0.714 m). glio's bounds: 0.3 m, below GNSS alone at seed 1,
  # and 0.5 deg, ~2.5x its rotation. lio: the posyaw-aligned ATE, 0.164 m (se3: 0.030 m).
  glio: {ate_trans_rmse_m_max: 0.3, ate_rot_rmse_deg_max: 0.5, row_switches_max: 0}
  lio: {ate_trans_rmse_m_max: 0.25, ate_rot_rmse_deg_max: 1.5, row_switches_max: 0}
  lo: {ate_trans_rmse_m_max: 0.2, ate_rot_rmse_deg_max: 2.0, row_switches_max: 1}
