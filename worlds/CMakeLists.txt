# The procedural orchard: pure geometry and seeded randomness (Eigen only).
glio_module(glio_worlds PUBLIC_LIBS Eigen3::Eigen glio_common)
