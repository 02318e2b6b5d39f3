# peach: a peach orchard: open-vase trees, 5 m rows, 3 m apart, low wide canopies.
name: peach
seed: 1
duration_s: 150.0
world:
  rows: 5
  row_length_m: 80.0
  row_spacing_m: 5.0
  tree_spacing_m: 3.0
  trunk_radius_m: 0.1
  trunk_height_m: 0.7
  canopy_radius_m: 1.5
  canopy_height_m: 2.0
  canopy_porosity: 0.35
robot:
  turn_radius_m: 2.5
lidar:
  preset: rs_ruby_plus_128
run:
  modes: [glio, lio, gnss]
