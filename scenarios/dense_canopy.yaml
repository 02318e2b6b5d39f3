# dense_canopy: large, nearly closed canopies (porosity 0.1) that shade the GNSS antenna and
# hide the next rows from the LiDAR.
name: dense_canopy
seed: 1
duration_s: 120.0
world:
  rows: 6
  row_length_m: 80.0
  row_spacing_m: 3.5
  canopy_radius_m: 1.2         # 2.4 m wide canopies leave a 1.1 m gap between rows
  canopy_height_m: 3.0
  canopy_porosity: 0.1
lidar:
  preset: rs_ruby_plus_128
gnss:
  canopy_loss_db: 10.0
run:
  modes: [glio, lio, gnss]
expect:                        # measured 0.015-0.03 m for glio (seed 1); the bound leaves margin
  glio: {ate_trans_rmse_m_max: 0.1, row_switches_max: 0}
  lio: {ate_trans_rmse_m_max: 0.5}
