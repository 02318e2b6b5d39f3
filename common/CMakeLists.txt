# Header-only pieces of every module: units.h, input_error.h, pose_interpolation.h, heading.h
# (Eigen only).
glio_module(glio_common PUBLIC_LIBS Eigen3::Eigen)
