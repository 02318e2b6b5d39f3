# false_fix: standard's orchard, with a wrong integer fix inside the first row: from 40 s to
# 70 s the receiver reports `fixed`, with the fixed solution's centimetre covariance, 0.3 m off
# across the row. A wrong fix of a few decimetres is what an RTK receiver gives under canopy
# when it validates a wrong set of integer ambiguities (15-20 cm "or more" under canopy, Aurora
# Navigation; REALISM-FACTS Part 2 sec. 4); it holds for tens of seconds, until the geometry
# changes (sim/gnss_config.h, GnssFalseFix). It passes the paper's 5 m health check; the GNSS
# filter's innovation gate must reject it (fusion/gnss_filter.h) and report it: detected_min
# counts the rejected fixes in the fault's window: at least 80 % of its 300.
name: false_fix
seed: 1
duration_s: 80.0
world:
  rows: 6
  row_length_m: 100.0
  row_spacing_m: 3.5
lidar:
  preset: rs_ruby_plus_128
faults:
  - {kind: gnss_false_fix, start_s: 40.0, duration_s: 30.0, offset_m: 0.3, azimuth_deg: 0.0,
     max_error_m: 0.1, recovery_s_max: 3.0, detected_min: 240}
run:
  modes: [glio, lio]
expect:                        # the issue's target: glio's error stays <= 0.1 m (faults.0)
  glio: {ate_trans_rmse_m_max: 0.05, row_switches_max: 0}
