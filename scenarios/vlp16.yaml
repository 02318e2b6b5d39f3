# vlp16: the standard orchard seen by a 16-beam Velodyne VLP-16: sparse scans, few points on
# the trunks.
name: vlp16
seed: 1
duration_s: 180.0
world:
  rows: 6
  row_length_m: 100.0
lidar:
  preset: vlp16
run:
  modes: [glio, lio, gnss]
expect:                        # measured 0.015-0.03 m for glio (seed 1); the bound leaves margin
  # glio: the anchored ATE (its headline), 0.198 m at seed 1 (se3-aligned: 0.024 m).
  glio: {ate_trans_rmse_m_max: 0.3, row_switches_max: 0}
  lio: {ate_trans_rmse_m_max: 0.5}
