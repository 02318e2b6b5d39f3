# quick: the default scenario of `glio run` (compiled into glio) and the reference to copy.
# A small apple orchard, a VLP-16, one lane, a headland U-turn and the next lane back: runs in
# the loop in seconds.
# Every key is optional (its default is what `glio run --print-config` shows); units are in the
# key names (_m metres, _s seconds, _hz hertz, _mps m/s, _deg degrees, _pct percent).
# Override any key from the command line: glio run --set world.rows=4 --set gnss.rate_hz=5
name: quick
seed: 1                        # seeds the orchard, the sensor noise and the GNSS sky (uint64)
duration_s: 75.0               # simulated time, including robot.standstill_s at the start

world:                         # the procedural orchard (worlds/world_config.h)
  rows: 3                      # tree rows; the robot drives the rows - 1 lanes between them
  row_length_m: 30.0           # length of each row
  row_spacing_m: 3.5           # distance between row centre lines (paper: 3.5 m)
  tree_spacing_m: 1.2          # distance between trees in a row (tall spindle: 0.9-1.5 m)
  position_jitter_m: 0.05      # random offset of each tree from its nominal spot
  missing_tree_prob: 0.03      # probability that a tree is absent (gaps in the row)
  row_curvature_m: 0.0         # lateral bow of a row at its middle (0: straight rows)
  trunk_radius_m: 0.06         # trunk radius (0.1-0.15 m diameter)
  trunk_height_m: 0.6          # height where the canopy starts
  canopy_radius_m: 0.6         # canopy half-width across the row
  canopy_height_m: 2.4         # canopy extent above the trunk (trees about 3 m tall)
  canopy_porosity: 0.3         # open fraction of the canopy: rays and GNSS signals pass the gaps
  headland_m: 6.0              # open ground beyond the row ends, where the robot turns
  terrain:
    amplitude_m: 0.05          # peak height of the smooth random ground bumps
    wavelength_m: 8.0          # dominant bump wavelength
    resolution_m: 0.25         # heightfield sample spacing
    slope_pct: 0.0             # gentle constant slope along the rows
  origin:                      # geodetic position of the world frame's origin
    lat_deg: 34.25
    lon_deg: 108.07
    alt_m: 450.0
  foliage:                     # crowns as leaf volumes (worlds/foliage_config.h); off: porous shells
    volumetric: false          # true: a Beer-Lambert leaf medium per crown, branches inside
    shape: ellipsoid           # ellipsoid (the shell's outline) | cone (tall spindle)
    lai_m2pm2: 1.6             # orchard LAI (Agronomy 2020 10(5):689: 1.2-2.0 for spindles)
    lad_m2pm3: 0.0             # leaf area density; 0: LAI * row_spacing * tree_spacing / crown volume
    g_function: 0.5            # leaf projection (spherical leaf angles: 0.5)
    scaffold_branches_min: 4   # scaffolds per tree (4-8 between 0.91 and 1.37 m, tall spindle)
    scaffold_branches_max: 8
    branch_low_m: 0.91
    branch_high_m: 1.37
    branch_radius_m: 0.015
    branch_angle_min_deg: 60.0 # from the vertical
    branch_angle_max_deg: 90.0
    leader: true               # central leader through the crown
  ground_cover:                # grass in the alleys (worlds/ground_cover_config.h)
    enabled: false
    height_m: 0.08             # mown sward height (assumption: inside the 2-10 cm cut heights)
    lai_m2pm2: 4.6             # sward intercepting 90 % of the light
    lad_m2pm3: 0.0             # 0: lai_m2pm2 / height_m
    g_function: 0.5
    herbicide_strip_m: 0.8     # bare strip each side of a tree row (USU: 0.76-0.91 m)

robot:                         # route (worlds/world_config.h) and vehicle (sim/robot_config.h)
  route: serpentine            # serpentine (every lane, U-turns in the headland) | single_row
  start_row: 0                 # lane the robot starts in (0 .. rows - 2)
  speed_mps: 1.0               # cruise speed along the lanes
  turn_radius_m: 1.75          # headland U-turn radius (half the row spacing)
  mass_kg: 60.0                # skid-steer robot mass
  physics_dt_s: 0.002          # MuJoCo time step (<= 2 ms)
  standstill_s: 3.0            # standing still at the start: the fusion core's IMU calibration
  max_accel_mps2: 0.5          # speed controller's acceleration limit

lidar:                         # spinning LiDAR (sim/lidar_config.h)
  preset: vlp16                # rs_ruby_plus_128 (the paper's) | vlp16 | os1_64 | hdl32
  rate_hz: 10.0                # scans per second

imu:                           # IMU (sim/imu_config.h)
  rate_hz: 200.0               # samples per second

gnss:                          # canopy-degraded GNSS receiver (sim/gnss_config.h)
  rate_hz: 10.0                # fixes per second
  outages: []                  # scheduled outages: [{start_s: 10.0, duration_s: 5.0}, ...]

fusion:                        # the GLIO core (fusion/config.h)
  mode: glio                   # glio (full pipeline) | lio (no GNSS) | lo (LiDAR only)
  gnss_health_distance_m: 5.0  # d_G, paper sec. 2.2: GNSS health check distance
  registration_check_m: 0.5    # rho, paper sec. 2.5: GNSS check of the registration
  imu_calibration_s: 3.0       # static IMU bias calibration at the start, sec. 2.1
  self_box_m: 1.0              # box around the LiDAR whose points (the robot itself) are dropped
  keyframe_distance_m: 5.0     # distance between map keyframes

run:
  modes: [glio]                # fusion modes run on the same simulated data: glio, lio, lo, gnss

expect:                        # thresholds a run checks (exit 1 if missed); < 0 or absent: off
  glio: {ate_trans_rmse_m_max: 0.15, ate_rot_rmse_deg_max: 1.0, row_switches_max: 0}
  # lio: {ate_trans_rmse_m_max: 1.0}
