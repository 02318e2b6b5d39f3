// Alignment of an estimate onto ground truth: Umeyama (evo core/geometry.py umeyama_alignment and
// core/trajectory.py align) and position + yaw (rpg_trajectory_evaluation align_trajectory.py
// alignPositionYaw, for estimators that observe gravity: roll and pitch errors stay visible).
// References: S. Umeyama, "Least-squares estimation of transformation parameters between two
// point patterns", IEEE TPAMI 13(4), 1991, doi:10.1109/34.88573; Z. Zhang, D. Scaramuzza, "A
// Tutorial on Quantitative Trajectory Evaluation for Visual(-Inertial) Odometry", IROS 2018.
#pragma once

#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/input_error.h"
#include "reports/tum_io.h"

namespace metrics {

using reports::Trajectory;

enum class AlignMode { kSe3, kSim3, kPosYaw, kNone };

// Parses "se3" | "sim3" | "posyaw" | "none"; false for anything else.
bool ParseAlignMode(const std::string& text, AlignMode* mode);
const char* ToString(AlignMode mode);

// p_gt ~= scale * R_gt_est * p_est + t_gt_est.
struct Similarity {
  Eigen::Matrix3d R_gt_est = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_gt_est_m = Eigen::Vector3d::Zero();
  double scale = 1.0;
};

// How well the matched positions determine the alignment's rotation, from the singular values
// d0 >= d1 >= d2 of the cross-covariance (in m^2): se3/sim3 need a second direction of spread
// (the rotation about the first is fixed by it), posyaw needs horizontal spread at all.
struct AlignmentCondition {
  Eigen::Vector3d singular_values = Eigen::Vector3d::Zero();  // se3/sim3: 3x3; posyaw: xy, 0
  double spread_ratio = 1.0;  // se3/sim3: sqrt(d1 / d0); posyaw: 1 (yaw needs no 2nd direction)
  double spread_m = 0.0;      // sqrt(d0): RMS extent along the first direction
  bool ill_conditioned = false;
  std::string warning;  // why, for tables and reports; empty when well conditioned
};

// se3/sim3: ill-conditioned when the second direction spreads less than this share of the first
// (a straight row: centimetres across, tens of metres along; the rotation about the row is then
// fitted to noise). posyaw: when the horizontal RMS extent is below kMinYawSpread_m.
inline constexpr double kMinSpreadRatio = 0.05;
inline constexpr double kMinYawSpread_m = 0.5;

// The condition of aligning x onto y with `mode` (kNone: always well conditioned).
AlignmentCondition AlignmentConditionOf(const std::vector<Eigen::Vector3d>& x,
                                        const std::vector<Eigen::Vector3d>& y,
                                        AlignMode mode);

// Least-squares rotation about z and translation mapping x onto y (1/n averages): the yaw
// maximising sum y_i . R_z x_i over the centred points, t = mean_y - R mean_x.
Similarity PosYaw(const std::vector<Eigen::Vector3d>& x, const std::vector<Eigen::Vector3d>& y);

// Least-squares similarity mapping points x onto y (1/n averages; a reflection is fixed by
// flipping the last singular direction; scale = trace(D S) / var(x) when with_scale, else 1).
Similarity Umeyama(const std::vector<Eigen::Vector3d>& x,
                   const std::vector<Eigen::Vector3d>& y,
                   bool with_scale);

// Applies p' = s R p + t and R' = R R_est (the scale never touches rotations).
Trajectory ApplySimilarity(const Similarity& S, const Trajectory& est);

// Aligns `est` onto `gt` (both already associated pair by pair) with the given mode; `none`
// returns `est` unchanged. Writes the similarity used to *similarity when given.
Trajectory AlignTrajectory(const Trajectory& gt,
                           const Trajectory& est,
                           AlignMode mode,
                           Similarity* similarity = nullptr);

}  // namespace metrics
