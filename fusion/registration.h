// Scan-to-map registration of the GLIO core (sec. 2.4, Eqs. 9-12): point-to-point ICP against
// the voxel-hash local map with a robust kernel and the adaptive correspondence threshold tau.
//
// Ground residuals (beyond the paper). Point-to-point ICP is biased on ground seen as LiDAR
// rings: the map's ground is sampled densely along each ring and metres apart across rings, so a
// moving scan's ground points find their nearest neighbours on the same rings, displaced
// radially, and are pulled back toward the pose the rings were taken from (PRBonn/kiss-icp issue
// 17). After the 3 s calibration standstill this held a 16-beam lo estimate at the start on flat
// ground, and a keyframe submap held glio/lio at the standstill keyframe on 128-beam orchard
// scans. With `source_normals`, a source point that has a normal (a ground point, classified by
// fusion/ground.h) uses the point-to-plane residual n^T (p - q), which constrains height, roll and
// pitch but not the position along the ground; all other points (trunks, canopy) keep the paper's
// point-to-point residual. This is the planar/non-planar split of GenZ-ICP (Lee et al., RA-L
// 2025) restricted to the ground. `fusion.ground_plane_residual: false` gives the paper's pure
// point-to-point registration.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "fusion/voxel_map.h"

namespace fusion {

// Registration settings (sec. 2.4, Eqs. 9-12), keys fusion.icp_* and others (config.h).
struct IcpConfig {
  int max_iterations = 12;       // KISS-ICP: 500; the IMU/GNSS prior needs far fewer
  double convergence = 1e-4;     // KISS-ICP convergence_criterion (norm of the update)
  int min_correspondences = 30;  // fewer: registration failed, the prior is kept
  // Correspondences of blocks of points on TBB threads (the same result with any thread count).
  bool parallel = true;
  // Of the odometry (not read by AlignPointsToMap):
  double initial_threshold_m = 0.5;  // tau before any model deviation was seen (KISS-ICP: 2)
  double range_noise_m = 0.1;        // delta_range of Eq. (12): range noise + map sampling
  // Beyond the paper: point-to-plane residuals on ground points, point-to-point elsewhere
  // (the ground-ring bias explained above). false: pure Eq. (9).
  bool ground_plane_residual = true;
};

struct IcpResult {
  Eigen::Isometry3d T_correction = Eigen::Isometry3d::Identity();  // Delta T of Eq. (10), in W
  int iterations = 0;
  int correspondences = 0;         // of the last iteration
  int ground_correspondences = 0;  // of those, point-to-plane ground residuals
  bool converged = false;
  bool ok = false;  // enough correspondences
};

// The map points near each source point, gathered in ICP's first iteration, one NearbyPoints per
// block of source points (fusion/voxel_map.h): the later iterations and RegistrationCovariance
// find the same correspondences as VoxelMap::Nearest, without its hash probes. Reused across
// scans, it allocates nothing in steady state.
struct CorrespondenceCache {
  std::vector<NearbyPoints> blocks;
};

// Covariance of a registration (beyond the paper), for the GNSS fusion (fusion/gnss_filter.h).
// The normal matrix of point-to-point ICP cannot give it: its translation block is sum w I, the
// same in every direction whatever the scene, because a point-to-point residual ignores that a
// point may slide along its surface. So each correspondence is weighted by the shape of the
// map around it, the Generalized-ICP form (Segal, Haehnel & Thrun, RSS 2009): information
// J^T Omega J with Omega from C_v, the covariance of the points of the matched voxel (flat for
// ground and walls, a line for a trunk or a wire, a ball for foliage; registration.cc,
// VoxelInformation), r = p - mu_v, and the residual scale sum w r^T Omega r / (d - 6) over the
// d constrained directions:
//   Cov = s^2 (sum w J^T Omega J)^-1,  J = [I, -[p]x],  order (t, theta), rotation about `center`.
// A corridor of smooth walls gives a large variance along it and a small one across it.
// `eps_m2` regularises perfectly flat voxels; `T_correction` is the ICP result (applied to
// `source_world`), the kernel and tau are the ICP's. `cache`: that ICP's, or null.
Eigen::Matrix<double, 6, 6> RegistrationCovariance(const std::vector<Eigen::Vector3f>& source_world,
                                                   const VoxelMap& map,
                                                   const Eigen::Isometry3d& T_correction,
                                                   double tau_m,
                                                   const Eigen::Vector3d& center,
                                                   double eps_m2,
                                                   bool parallel,
                                                   const CorrespondenceCache* cache = nullptr);

// Eq. (9)-(10): Delta T = argmin sum rho(||Delta T p_i - s_j||) over C = {||p_i - s_j|| < tau},
// Gauss-Newton with a Geman-McClure kernel of scale tau / 3 (KISS-ICP) on the left-perturbed
// SE(3) increment. `source_world` is the deskewed scan already in W (the prior); the result
// starts from `initial` (identity: trust the prior).
// `source_normals` (optional, one per source point, zero for none): the ground residuals above.
// `cache` (optional): filled with the correspondence lists, for RegistrationCovariance.
IcpResult AlignPointsToMap(const std::vector<Eigen::Vector3f>& source_world,
                           const VoxelMap& map,
                           double tau_m,
                           const IcpConfig& config,
                           const Eigen::Isometry3d& initial = Eigen::Isometry3d::Identity(),
                           const std::vector<Eigen::Vector3f>* source_normals = nullptr,
                           CorrespondenceCache* cache = nullptr);

// Eq. (11): delta_p = 2 r_max sin(Theta(R) / 2) + ||t||, the largest point displacement within
// r_max that a rigid motion (R, t) causes.
double PointDisplacementBound(const Eigen::Isometry3d& T, double max_range_m);

// Eq. (12): tau = sqrt(delta_p^2 + delta_range^2).
double CorrespondenceThreshold(double delta_p_m, double delta_range_m);

// Adaptive threshold (sec. 2.4). The paper bounds how far the registration may deviate from the
// IMU/GNSS prediction; as in KISS-ICP we take delta_p as the RMS of Eq. (11) over the observed
// model deviations (prior^-1 * registered) of the past scans, and `initial_delta_p_m` before any.
class AdaptiveThreshold {
 public:
  // Deviations below `min_deviation_m` are not counted (KISS-ICP's min_motion_th, used in mode
  // lo, whose constant-velocity prior is exact while standing and would shrink tau to nothing).
  AdaptiveThreshold(double max_range_m,
                    double delta_range_m,
                    double initial_delta_p_m,
                    double min_deviation_m = 0.0);
  void Update(const Eigen::Isometry3d& model_deviation);
  double Tau() const;
  double DeltaP() const;

 private:
  double max_range_m_;
  double delta_range_m_;
  double initial_delta_p_m_;
  double min_deviation_m_;
  double sum_sq_ = 0.0;
  int num_ = 0;
};

}  // namespace fusion
