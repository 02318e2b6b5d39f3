# paper_table2: the paper's Table 2 comparison as side-by-side runs on the same simulated data:
# GLIO (full pipeline), LIO (no GNSS, DLIO-like) and LO (LiDAR only, KISS-ICP-like).
name: paper_table2
seed: 1
duration_s: 180.0
world:
  rows: 6
  row_length_m: 100.0
  row_spacing_m: 3.5
lidar:
  preset: rs_ruby_plus_128
run:
  modes: [glio, lio, lo, gnss]
expect:                        # glio at the issue's target; the baselines only must not diverge
  # glio: the anchored ATE (its headline), 0.066 m at seed 1; lio and lo: posyaw / se3 aligned.
  glio: {ate_trans_rmse_m_max: 0.10, ate_rot_rmse_deg_max: 0.5, row_switches_max: 0}
  lio: {ate_trans_rmse_m_max: 0.5}
  lo: {ate_trans_rmse_m_max: 0.5}
