# pear: a pear orchard: wider rows (4.5 m), trees about 2 m apart with bigger canopies.
name: pear
seed: 1
duration_s: 150.0
world:
  rows: 5
  row_length_m: 80.0
  row_spacing_m: 4.5
  tree_spacing_m: 2.0
  trunk_radius_m: 0.08
  trunk_height_m: 0.8
  canopy_radius_m: 1.1
  canopy_height_m: 2.8
  canopy_porosity: 0.25
robot:
  turn_radius_m: 2.25          # half the row spacing
lidar:
  preset: rs_ruby_plus_128
run:
  modes: [glio, lio, gnss]
