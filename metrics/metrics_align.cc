// Umeyama alignment, following evo's umeyama_alignment step by step; position + yaw alignment;
// the condition of both.
#include "metrics/metrics_align.h"

#include <fmt/format.h>

#include <Eigen/SVD>
#include <cmath>
#include <limits>

namespace metrics {

namespace {

// Means, the variance of x about its mean and the cross-covariance sum (y - my)(x - mx)^T, all
// averaged over n (evo's 1/n convention).
struct Moments {
  Eigen::Vector3d mean_x = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_y = Eigen::Vector3d::Zero();
  double sigma_x = 0.0;
  Eigen::Matrix3d cov_xy = Eigen::Matrix3d::Zero();
};

Moments ComputeMoments(const std::vector<Eigen::Vector3d>& x,
                       const std::vector<Eigen::Vector3d>& y) {
  if (x.size() != y.size() || x.empty()) {
    throw glio::InputError("alignment needs the same, non-zero number of points on both sides");
  }
  const double n = static_cast<double>(x.size());
  Moments m;
  for (std::size_t i = 0; i < x.size(); ++i) {
    m.mean_x += x[i];
    m.mean_y += y[i];
  }
  m.mean_x /= n;
  m.mean_y /= n;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Eigen::Vector3d dx = x[i] - m.mean_x;
    m.sigma_x += dx.squaredNorm();
    m.cov_xy += (y[i] - m.mean_y) * dx.transpose();
  }
  m.sigma_x /= n;
  m.cov_xy /= n;
  return m;
}

}  // namespace

bool ParseAlignMode(const std::string& text, AlignMode* mode) {
  if (text == "se3") {
    *mode = AlignMode::kSe3;
  } else if (text == "sim3") {
    *mode = AlignMode::kSim3;
  } else if (text == "posyaw") {
    *mode = AlignMode::kPosYaw;
  } else if (text == "none") {
    *mode = AlignMode::kNone;
  } else {
    return false;
  }
  return true;
}

const char* ToString(AlignMode mode) {
  switch (mode) {
    case AlignMode::kSe3:
      return "se3";
    case AlignMode::kSim3:
      return "sim3";
    case AlignMode::kPosYaw:
      return "posyaw";
    case AlignMode::kNone:
      return "none";
  }
  return "se3";
}

Similarity Umeyama(const std::vector<Eigen::Vector3d>& x,
                   const std::vector<Eigen::Vector3d>& y,
                   bool with_scale) {
  const Moments mo = ComputeMoments(x, y);
  const Eigen::Vector3d& mean_x = mo.mean_x;
  const Eigen::Vector3d& mean_y = mo.mean_y;
  const double sigma_x = mo.sigma_x;
  const Eigen::Matrix3d& cov_xy = mo.cov_xy;

  // SVD of the cross-covariance: cov = U D V^T.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov_xy, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d d = svd.singularValues();
  int rank = 0;
  for (int i = 0; i < 3; ++i) rank += d[i] > std::numeric_limits<double>::epsilon() ? 1 : 0;
  if (rank < 2) {
    throw glio::InputError(
        "degenerate covariance rank: the matched positions span fewer than 2 directions, "
        "Umeyama alignment is not possible");
  }

  // Fix a reflection by flipping the last singular direction.
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) S(2, 2) = -1.0;

  Similarity out;
  out.R_gt_est = svd.matrixU() * S * svd.matrixV().transpose();
  out.scale = with_scale ? (d.asDiagonal() * S).trace() / sigma_x : 1.0;
  out.t_gt_est_m = mean_y - out.scale * (out.R_gt_est * mean_x);
  return out;
}

Similarity PosYaw(const std::vector<Eigen::Vector3d>& x, const std::vector<Eigen::Vector3d>& y) {
  const Moments mo = ComputeMoments(x, y);
  // y . R_z(a) x = cos(a) (yx xx + yy xy) + sin(a) (yy xx - yx xy), summed: the maximum is at
  // a = atan2(H10 - H01, H00 + H11) with H = cov_xy (rows y, columns x).
  const Eigen::Matrix3d& H = mo.cov_xy;
  const double yaw = std::atan2(H(1, 0) - H(0, 1), H(0, 0) + H(1, 1));
  Similarity out;
  out.R_gt_est = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  out.t_gt_est_m = mo.mean_y - out.R_gt_est * mo.mean_x;
  return out;
}

AlignmentCondition AlignmentConditionOf(const std::vector<Eigen::Vector3d>& x,
                                        const std::vector<Eigen::Vector3d>& y,
                                        AlignMode mode) {
  AlignmentCondition c;
  if (mode == AlignMode::kNone) return c;
  const Moments mo = ComputeMoments(x, y);
  if (mode == AlignMode::kPosYaw) {
    const Eigen::Matrix2d H = mo.cov_xy.topLeftCorner<2, 2>();
    const Eigen::Vector2d d = Eigen::JacobiSVD<Eigen::Matrix2d>(H).singularValues();
    c.singular_values = Eigen::Vector3d(d[0], d[1], 0.0);
    c.spread_m = std::sqrt(d[0]);
    c.ill_conditioned = c.spread_m < kMinYawSpread_m;
    if (c.ill_conditioned) {
      c.warning = fmt::format(
          "ill-conditioned posyaw alignment: the positions spread {:.3g} m horizontally "
          "(< {} m), the yaw is fitted to noise",
          c.spread_m, kMinYawSpread_m);
    }
    return c;
  }
  const Eigen::Vector3d d = Eigen::JacobiSVD<Eigen::Matrix3d>(mo.cov_xy).singularValues();
  c.singular_values = d;
  c.spread_m = std::sqrt(std::max(d[0], 0.0));
  c.spread_ratio = d[0] > 0.0 ? std::sqrt(std::max(d[1], 0.0) / d[0]) : 0.0;
  c.ill_conditioned = c.spread_ratio < kMinSpreadRatio;
  if (c.ill_conditioned) {
    c.warning = fmt::format(
        "ill-conditioned {} alignment: singular values {:.3g}, {:.3g}, {:.3g} m^2 (second "
        "direction spreads {:.3g} of the first, < {}); the rotation about the first direction "
        "is fitted to noise, its rotation error is not meaningful",
        ToString(mode), d[0], d[1], d[2], c.spread_ratio, kMinSpreadRatio);
  }
  return c;
}

Trajectory ApplySimilarity(const Similarity& S, const Trajectory& est) {
  Trajectory out;
  out.Reserve(est.size());
  const Eigen::Quaterniond q_align(S.R_gt_est);
  for (std::size_t i = 0; i < est.size(); ++i) {
    out.t_s.push_back(est.t_s[i]);
    out.position_m.push_back(S.R_gt_est * (S.scale * est.position_m[i]) + S.t_gt_est_m);
    out.rotation.push_back((q_align * est.rotation[i]).normalized());
  }
  return out;
}

Trajectory AlignTrajectory(const Trajectory& gt,
                           const Trajectory& est,
                           AlignMode mode,
                           Similarity* similarity) {
  Similarity S;
  if (mode == AlignMode::kPosYaw) {
    S = PosYaw(est.position_m, gt.position_m);
  } else if (mode != AlignMode::kNone) {
    S = Umeyama(est.position_m, gt.position_m, mode == AlignMode::kSim3);
  }
  if (similarity != nullptr) *similarity = S;
  return mode == AlignMode::kNone ? est : ApplySimilarity(S, est);
}

}  // namespace metrics
