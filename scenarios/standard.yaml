# standard: the paper's setting. A 6-row x 100 m tall-spindle apple orchard (3.5 m rows), the
# RoboSense RS-Ruby Plus 128-beam LiDAR, GNSS degraded by the canopy; 3 minutes drive the first
# lane, the headland U-turn and most of the second lane. Keys and units: see quick.yaml.
name: standard
seed: 1
duration_s: 180.0
world:
  rows: 6
  row_length_m: 100.0
  row_spacing_m: 3.5
  tree_spacing_m: 1.2
  canopy_porosity: 0.3
robot:
  route: serpentine
  start_row: 0
  speed_mps: 1.0
lidar:
  preset: rs_ruby_plus_128
  rate_hz: 10.0
gnss:
  rate_hz: 10.0
  elevation_mask_deg: 10.0     # satellites below this elevation are not tracked
  canopy_loss_db: 6.0          # signal loss per canopy crossing on the line of sight
run:
  modes: [glio, lio, gnss]
expect:                        # issue targets (paper's orchard result: 0.068 m / 0.856 deg)
  # glio's threshold is on its headline, the anchored (unaligned) ATE: 0.066 m at seed 1 (its
  # se3-aligned ATE, which the 0.05 m limit was set for, is 0.015 m).
  glio: {ate_trans_rmse_m_max: 0.10, ate_rot_rmse_deg_max: 0.5, row_switches_max: 0}
