# bumpy: uneven ground (0.15 m bumps every ~4 m): pitch and roll excite the IMU and tilt the
# LiDAR scans.
name: bumpy
seed: 1
duration_s: 120.0
world:
  rows: 4
  row_length_m: 60.0
  terrain:
    amplitude_m: 0.15
    wavelength_m: 4.0
    resolution_m: 0.1
lidar:
  preset: rs_ruby_plus_128
run:
  modes: [glio, lio, gnss]
expect:                        # measured 0.015-0.03 m for glio (seed 1); the bound leaves margin
  glio: {ate_trans_rmse_m_max: 0.1, row_switches_max: 0}
  lio: {ate_trans_rmse_m_max: 0.5}
