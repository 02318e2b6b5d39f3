// Trajectories as the TUM RGB-D benchmark writes them: one pose per line, `t x y z qx qy qz qw`.
// The same reader serves `glio eval`, the run folders (gt.tum, est.tum, gnss.tum) and
// `glio render`, so every tool sees a file the same way (evo's file_interface conventions).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "common/input_error.h"

namespace reports {

// Bounds of a TUM line: coordinates beyond any Earth-bound trajectory (assumption: 1e9 m, far
// beyond ECEF's 6.4e6 m and UTM's 1e7 m northings) and stamps beyond 1e12 s (Unix time is
// 1.8e9 s) are rejected, so that no metric overflows to inf or NaN.
inline constexpr double kMaxTumCoordinate_m = 1e9;
inline constexpr double kMaxTumStamp_s = 1e12;

// A sequence of stamped poses T_frame_body (structure of arrays, all of the same size).
struct Trajectory {
  std::vector<double> t_s;
  std::vector<Eigen::Vector3d> position_m;
  std::vector<Eigen::Quaterniond> rotation;  // unit, Hamilton

  std::size_t size() const { return t_s.size(); }
  bool empty() const { return t_s.empty(); }
  void Reserve(std::size_t n);
  // Appends one pose; the quaternion is normalised.
  void Push(double t_s, const Eigen::Vector3d& p_m, const Eigen::Quaterniond& q);
  // The pose at index i as an isometry.
  Eigen::Isometry3d Pose(std::size_t i) const;
  // Keeps only the poses at the given indices, in that order (repeats allowed).
  Trajectory Select(const std::vector<int>& indices) const;
};

// Reads a TUM file: '#' lines and blank lines are skipped; every other line must hold exactly
// 8 finite numbers with a non-zero quaternion, which is normalised. Throws glio::InputError
// (common/input_error.h, exit code 2) "path:line: ..." on a malformed line and "path: cannot open
// file" when the file cannot be opened.
Trajectory ReadTum(const std::string& path);
// Parses TUM text; `name` is used in error messages in place of a path.
Trajectory ParseTum(const std::string& text, const std::string& name);

// Writes a TUM file (9 significant digits for stamps' fractions, 1e-9 m positions), atomically.
// Throws std::runtime_error naming the path on I/O failure.
void WriteTum(const std::string& path, const Trajectory& trajectory);
// The text WriteTum writes.
std::string FormatTum(const Trajectory& trajectory);

// Writes `text` to `path` through a temporary file in the same folder and a rename, so a reader
// never sees a half-written file. Throws std::runtime_error naming the path.
void WriteFileAtomic(const std::string& path, const std::string& text);

}  // namespace reports
