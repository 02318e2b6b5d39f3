// Units and constants shared by every module: one definition of pi and of the degree.
// Header-only, standard library only, so the dependency rule (DESIGN.md) lets every module,
// fusion/ and worlds/ included, use it.
#pragma once

namespace glio::units {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;

}  // namespace glio::units
