# outage_60s: standard, with a scheduled 60 s GNSS outage while the robot is inside the first
# row (from 30 s to 90 s): measures drift without GNSS and the recovery when it returns.
name: outage_60s
seed: 1
duration_s: 180.0
world:
  rows: 6
  row_length_m: 100.0
  row_spacing_m: 3.5
lidar:
  preset: rs_ruby_plus_128
gnss:
  outages:
    - start_s: 30.0
      duration_s: 60.0
run:
  modes: [glio, lio, gnss]
expect:                        # a 60 s outage in a row: max error <= 0.3 m, recovery <= 3 s
  glio: {ate_trans_rmse_m_max: 0.05, outage_max_error_m_max: 0.3, recovery_s_max: 3.0,
         row_switches_max: 0}
  lio: {ate_trans_rmse_m_max: 0.5}
