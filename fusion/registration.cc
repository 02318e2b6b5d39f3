// Point-to-point scan-to-map ICP with adaptive threshold.
// References: Sun et al., Remote Sensing 16:2907 (2024), sec. 2.4; Vizzo et al., KISS-ICP,
// RA-L 2023, arXiv:2209.15397, Eqs. (3)-(6) and Registration.cpp.
#include "fusion/registration.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>

#include "fusion/imu.h"

namespace fusion {

namespace {

// Normal equations of one block of source points (Eqs. 9-10).
struct NormalEquations {
  Eigen::Matrix<double, 6, 6> JtJ = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> Jtr = Eigen::Matrix<double, 6, 1>::Zero();
  int n = 0;
  int ground = 0;
};

// Source points per block. Blocks are summed in index order, so the result does not depend on
// the number of threads (determinism with TBB).
constexpr std::size_t kBlockPoints = 1024;

// Runs body(block, begin, end) over the blocks of kBlockPoints source points, on TBB threads when
// `parallel`. Each block writes its own slot; callers sum the slots in block order.
template <class Body>
void ForEachBlock(std::size_t num_points, bool parallel, const Body& body) {
  const std::size_t num_blocks = (num_points + kBlockPoints - 1) / kBlockPoints;
  auto run = [&](std::size_t b) {
    const std::size_t begin = b * kBlockPoints;
    body(b, begin, std::min(num_points, begin + kBlockPoints));
  };
  if (parallel && num_blocks > 1) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, num_blocks, 1),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        for (std::size_t b = range.begin(); b != range.end(); ++b) run(b);
                      });
  } else {
    for (std::size_t b = 0; b < num_blocks; ++b) run(b);
  }
}

// KISS-ICP's Geman-McClure weight of a squared residual, kernel scale k: k^2 / (k + r^2)^2.
double GemanMcClureWeight(double residual_sq, double kernel) {
  const double denom = kernel + residual_sq;
  return kernel * kernel / (denom * denom);
}

// Gathering radius of the correspondence lists: tau plus how far ICP may still move a point
// without a new probe of the map. A point moved further is looked up in the map (the result is
// the same). 1.25 tau: with the lists scanned by shells (voxel_map.h) a longer list costs little
// to search but still costs its gathering. Over the first 25 s of the standard orchard (mode
// lo, callgrind), the lists' gathering and search took 3.3 G instructions with 1.25 tau, 3.5 G
// with 1.35 and 3.9 G with 1.5; the queries that moved out of reach and went to the map took
// 0.02 G of them.
constexpr float kGatherRadiusOverTau = 1.25f;

// The normal equations are summed in their lower triangle (the one LDLT reads; the solve fills
// the upper one), term by term as the dense products w J^T J and w J^T r would sum them, with
// the terms that are zero by the Jacobian's structure left out (adding an exact zero changes no
// bit), so the sums are the dense products' to the last bit at a third of the multiplications.

// Ground rows: lower triangle of w J J^T for one 6-vector J.
void AddLowerOuter(double w,
                   const Eigen::Matrix<double, 6, 1>& J,
                   Eigen::Matrix<double, 6, 6>* JtJ) {
  for (int j = 0; j < 6; ++j) {
    for (int i = j; i < 6; ++i) (*JtJ)(i, j) += (w * J(i)) * J(j);
  }
}

// Point-to-point rows (Eq. 9): J = [I, A] with the left-perturbation A = -[p]x, whose rows are
// (0, pz, -py), (-pz, 0, px), (py, -px, 0).
void AddPointToPoint(double w,
                     const Eigen::Vector3d& p,
                     const Eigen::Vector3d& r,
                     NormalEquations* ne) {
  const double wx = w * p.x(), wy = w * p.y(), wz = w * p.z();
  Eigen::Matrix<double, 6, 6>& H = ne->JtJ;
  H(0, 0) += w;
  H(1, 1) += w;
  H(2, 2) += w;
  // Rows 3-5, columns 0-2: w A^T.
  H(3, 1) += -wz;
  H(3, 2) += wy;
  H(4, 0) += wz;
  H(4, 2) += -wx;
  H(5, 0) += -wy;
  H(5, 1) += wx;
  // Rows and columns 3-5: w A^T A, summed over A's rows in order.
  H(3, 3) += wz * p.z() + wy * p.y();
  H(4, 3) += -(wx * p.y());
  H(4, 4) += wz * p.z() + wx * p.x();
  H(5, 3) += -(wx * p.z());
  H(5, 4) += -(wy * p.z());
  H(5, 5) += wy * p.y() + wx * p.x();
  Eigen::Matrix<double, 6, 1>& g = ne->Jtr;
  g(0) += w * r.x();
  g(1) += w * r.y();
  g(2) += w * r.z();
  g(3) += -wz * r.y() + wy * r.z();
  g(4) += wz * r.x() + -wx * r.z();
  g(5) += -wy * r.x() + wx * r.y();
}

void AccumulateBlock(const std::vector<Eigen::Vector3f>& source_world,
                     const std::vector<Eigen::Vector3f>* normals,
                     std::size_t begin,
                     std::size_t end,
                     const VoxelMap& map,
                     const Eigen::Matrix3f& R,
                     const Eigen::Vector3f& t,
                     float tau,
                     double kernel,
                     bool gather,
                     NearbyPoints* near,
                     NormalEquations* out) {
  NormalEquations ne;
  // The moved source points; filled only in the first iteration, which lists the map points near
  // them all before the first query (NearbyPoints::AddAll).
  std::array<Eigen::Vector3f, kBlockPoints> moved;
  if (gather) {
    near->Reset(map, kGatherRadiusOverTau * tau);
    for (std::size_t i = begin; i < end; ++i) moved[i - begin] = R * source_world[i] + t;
    near->AddAll(moved.data(), end - begin);
  }
  for (std::size_t i = begin; i < end; ++i) {
    const Eigen::Vector3f p = gather ? moved[i - begin] : R * source_world[i] + t;
    Eigen::Vector3f q;
    float d2 = 0.0f;
    // Eq. (9): correspondences by voxel-hash nearest neighbour within tau.
    if (!near->Nearest(map, i - begin, p, tau, &q, &d2)) continue;
    ++ne.n;
    const Eigen::Vector3d pd = p.cast<double>();
    if (normals != nullptr && !(*normals)[i].isZero()) {
      // Ground: point-to-plane r = n^T (p - q) with the source normal carried by the current
      // rotation, J = n^T [I, -[p]x] = [n^T, (p x n)^T] (registration.h).
      const Eigen::Vector3d nrm = (R * (*normals)[i]).cast<double>();
      const double r = nrm.dot((p - q).cast<double>());
      const double w = GemanMcClureWeight(r * r, kernel);
      Eigen::Matrix<double, 6, 1> J;
      J.head<3>() = nrm;
      J.tail<3>() = pd.cross(nrm);
      AddLowerOuter(w, J, &ne.JtJ);
      ne.Jtr.noalias() += (w * r) * J;
      ++ne.ground;
      continue;
    }
    const Eigen::Vector3d r = (p - q).cast<double>();
    const double w = GemanMcClureWeight(r.squaredNorm(), kernel);
    AddPointToPoint(w, pd, r, &ne);
  }
  *out = ne;
}

}  // namespace

IcpResult AlignPointsToMap(const std::vector<Eigen::Vector3f>& source_world,
                           const VoxelMap& map,
                           double tau_m,
                           const IcpConfig& config,
                           const Eigen::Isometry3d& initial,
                           const std::vector<Eigen::Vector3f>* source_normals,
                           CorrespondenceCache* cache) {
  IcpResult result;
  result.T_correction = initial;
  const float tau = static_cast<float>(tau_m);
  // KISS-ICP: Geman-McClure kernel with scale = threshold / 3.
  const double kernel = tau_m / 3.0;
  const std::size_t num_blocks = (source_world.size() + kBlockPoints - 1) / kBlockPoints;
  std::vector<NormalEquations> blocks(num_blocks);
  CorrespondenceCache local;
  if (cache == nullptr) cache = &local;
  cache->blocks.resize(num_blocks);
  for (int it = 0; it < config.max_iterations; ++it) {
    const Eigen::Matrix3f R = result.T_correction.linear().cast<float>();
    const Eigen::Vector3f t = result.T_correction.translation().cast<float>();
    ForEachBlock(source_world.size(), config.parallel,
                 [&](std::size_t b, std::size_t begin, std::size_t end) {
                   AccumulateBlock(source_world, source_normals, begin, end, map, R, t, tau, kernel,
                                   it == 0, &cache->blocks[b], &blocks[b]);
                 });
    NormalEquations total;
    for (const NormalEquations& ne : blocks) {
      total.JtJ += ne.JtJ;
      total.Jtr += ne.Jtr;
      total.n += ne.n;
      total.ground += ne.ground;
    }
    const int n = total.n;
    result.correspondences = n;
    result.ground_correspondences = total.ground;
    result.iterations = it + 1;
    if (n < config.min_correspondences) {
      result.ok = false;
      return result;
    }
    total.JtJ.triangularView<Eigen::StrictlyUpper>() = total.JtJ.transpose();
    // Eq. (10): Gauss-Newton step. A relative damping keeps directions the scene does not
    // constrain (e.g. along a bare field where only ground planes match) at the prior.
    const double damping = 1e-6 * total.JtJ.trace() / 6.0 + 1e-12;
    total.JtJ.diagonal().array() += damping;
    const Eigen::Matrix<double, 6, 1> dx = total.JtJ.ldlt().solve(-total.Jtr);
    if (!dx.allFinite()) {
      result.ok = false;
      return result;
    }
    Eigen::Isometry3d dT = Eigen::Isometry3d::Identity();
    dT.linear() = ExpSo3(dx.tail<3>()).toRotationMatrix();
    dT.translation() = dx.head<3>();
    result.T_correction = dT * result.T_correction;
    if (dx.norm() < config.convergence) {
      result.converged = true;
      break;
    }
  }
  result.ok = true;
  return result;
}

namespace {

struct Information {
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
  double chi2 = 0.0;
  int dof = 0;  // constrained directions summed over the correspondences
};

// Generalized-ICP's plane model (Segal et al. 2009: eigenvalues (1, 1, eps)), extended to lines:
// a voxel whose smallest spread is under a tenth of its largest is a surface or a line, its
// extended directions get a variance of 1 m^2 (no information along the surface or the line)
// and its thin ones their spread plus eps; a voxel spread about evenly (foliage) keeps its
// covariance plus eps. Returns the information matrix; `dof` counts the thin directions.
Eigen::Matrix3d VoxelInformation(const Eigen::Matrix3d& cov, double eps_m2, int* dof) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(cov);
  const Eigen::Vector3d l = es.eigenvalues().cwiseMax(0.0);  // ascending
  Eigen::Vector3d inv;
  *dof = 0;
  const bool anisotropic = l(0) < 0.1 * l(2);
  for (int k = 0; k < 3; ++k) {
    if (anisotropic && l(k) >= 0.1 * l(2)) {
      inv(k) = 1.0;
    } else {
      inv(k) = 1.0 / (l(k) + eps_m2);
      ++*dof;
    }
  }
  return es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose();
}

void AccumulateInformation(const std::vector<Eigen::Vector3f>& source_world,
                           std::size_t begin,
                           std::size_t end,
                           const VoxelMap& map,
                           const Eigen::Matrix3f& R,
                           const Eigen::Vector3f& t,
                           float tau,
                           double kernel,
                           const Eigen::Vector3d& center,
                           double eps_m2,
                           const NearbyPoints* near,
                           Information* out) {
  Information info;
  for (std::size_t i = begin; i < end; ++i) {
    const Eigen::Vector3f p = R * source_world[i] + t;
    Eigen::Vector3f q;
    float d2 = 0.0f;
    const bool found = near != nullptr ? near->Nearest(map, i - begin, p, tau, &q, &d2)
                                       : map.Nearest(p, tau, &q, &d2);
    if (!found) continue;
    Eigen::Vector3d mean;
    Eigen::Matrix3d cov;
    if (!map.VoxelStatistics(q, 3, &mean, &cov)) {
      mean = q.cast<double>();
      cov.setZero();
    }
    int dof = 0;
    const Eigen::Matrix3d omega = VoxelInformation(cov, eps_m2, &dof);
    const Eigen::Vector3d pd = p.cast<double>();
    const Eigen::Vector3d r = pd - mean;
    const double w = GemanMcClureWeight(static_cast<double>(d2), kernel);
    const Eigen::Vector3d lever = pd - center;
    Eigen::Matrix<double, 3, 6> J;
    J.leftCols<3>().setIdentity();
    J.rightCols<3>() << 0.0, lever.z(), -lever.y(), -lever.z(), 0.0, lever.x(), lever.y(),
        -lever.x(), 0.0;
    info.H.noalias() += w * J.transpose() * omega * J;
    info.chi2 += w * r.dot(omega * r);
    info.dof += dof;
  }
  *out = info;
}

}  // namespace

Eigen::Matrix<double, 6, 6> RegistrationCovariance(const std::vector<Eigen::Vector3f>& source_world,
                                                   const VoxelMap& map,
                                                   const Eigen::Isometry3d& T_correction,
                                                   double tau_m,
                                                   const Eigen::Vector3d& center,
                                                   double eps_m2,
                                                   bool parallel,
                                                   const CorrespondenceCache* cache) {
  const Eigen::Matrix3f R = T_correction.linear().cast<float>();
  const Eigen::Vector3f t = T_correction.translation().cast<float>();
  const std::size_t num_blocks = (source_world.size() + kBlockPoints - 1) / kBlockPoints;
  std::vector<Information> blocks(num_blocks);
  // The ICP's lists, if they were gathered for these source points (else the map's search).
  const bool cached = cache != nullptr && cache->blocks.size() == num_blocks;
  ForEachBlock(
      source_world.size(), parallel, [&](std::size_t b, std::size_t begin, std::size_t end) {
        const NearbyPoints* near =
            cached && cache->blocks[b].size() == end - begin ? &cache->blocks[b] : nullptr;
        AccumulateInformation(source_world, begin, end, map, R, t, static_cast<float>(tau_m),
                              tau_m / 3.0, center, eps_m2, near, &blocks[b]);
      });
  Information total;
  for (const Information& b : blocks) {
    total.H += b.H;
    total.chi2 += b.chi2;
    total.dof += b.dof;
  }
  // Unconstrained directions keep a bounded variance: the same relative damping as the solve.
  total.H.diagonal().array() += 1e-9 * total.H.trace() / 6.0 + 1e-12;
  const double s2 = total.dof > 6 ? total.chi2 / (total.dof - 6.0) : 1.0;
  return s2 * total.H.ldlt().solve(Eigen::Matrix<double, 6, 6>::Identity());
}

double PointDisplacementBound(const Eigen::Isometry3d& T, double max_range_m) {
  const double theta = Eigen::AngleAxisd(T.linear()).angle();
  return 2.0 * max_range_m * std::sin(0.5 * theta) + T.translation().norm();
}

double CorrespondenceThreshold(double delta_p_m, double delta_range_m) {
  return std::sqrt(delta_p_m * delta_p_m + delta_range_m * delta_range_m);
}

AdaptiveThreshold::AdaptiveThreshold(double max_range_m,
                                     double delta_range_m,
                                     double initial_delta_p_m,
                                     double min_deviation_m)
    : max_range_m_(max_range_m),
      delta_range_m_(delta_range_m),
      initial_delta_p_m_(initial_delta_p_m),
      min_deviation_m_(min_deviation_m) {}

void AdaptiveThreshold::Update(const Eigen::Isometry3d& model_deviation) {
  const double d = PointDisplacementBound(model_deviation, max_range_m_);
  if (!std::isfinite(d) || d < min_deviation_m_) return;
  sum_sq_ += d * d;
  ++num_;
}

double AdaptiveThreshold::DeltaP() const {
  return num_ == 0 ? initial_delta_p_m_ : std::sqrt(sum_sq_ / num_);
}

double AdaptiveThreshold::Tau() const { return CorrespondenceThreshold(DeltaP(), delta_range_m_); }

}  // namespace fusion
