# vineyard: narrow rows (2.5 m) of vines 1 m apart: thin trunks, low narrow canopy walls.
name: vineyard
seed: 1
duration_s: 150.0
world:
  rows: 6
  row_length_m: 80.0
  row_spacing_m: 2.5
  tree_spacing_m: 1.0
  position_jitter_m: 0.03
  trunk_radius_m: 0.04
  trunk_height_m: 0.7
  canopy_radius_m: 0.35
  canopy_height_m: 1.2
  canopy_porosity: 0.4
robot:
  turn_radius_m: 1.25
lidar:
  preset: vlp16
run:
  modes: [glio, lio, gnss]
