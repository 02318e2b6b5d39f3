// NLOS multipath, wrong integer fixes and their geometry (see sim/gnss_errors.h).
#include "sim/gnss_errors.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "common/units.h"

using glio::units::kPi;

namespace sim {
namespace {

bool Contains(const std::vector<Eigen::Vector3d>& set, const Eigen::Vector3d& v) {
  return std::any_of(set.begin(), set.end(), [&](const Eigen::Vector3d& u) { return u == v; });
}

}  // namespace

Eigen::Vector3d ProjectRangeErrors(const std::vector<Eigen::Vector3d>& los_enu,
                                   const std::vector<double>& bias_m) {
  if (los_enu.size() < 4 || los_enu.size() != bias_m.size()) return Eigen::Vector3d::Zero();
  Eigen::Matrix4d normal = Eigen::Matrix4d::Zero();
  Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
  for (std::size_t i = 0; i < los_enu.size(); ++i) {
    const Eigen::Vector3d& l = los_enu[i];
    const Eigen::Vector4d g(-l.x(), -l.y(), -l.z(), 1.0);
    normal += g * g.transpose();
    rhs += g * bias_m[i];
  }
  const Eigen::FullPivLU<Eigen::Matrix4d> lu(normal);
  if (lu.rank() < 4) return Eigen::Vector3d::Zero();
  return lu.solve(rhs).head<3>();
}

double ReflectionExcessPath_m(double horizontal_distance_m, double elevation_rad) {
  return 2.0 * horizontal_distance_m * std::cos(elevation_rad);
}

double CarrierMultipathError_m(double excess_m, double amplitude, double wavelength_m) {
  const double phi = 2.0 * kPi * excess_m / wavelength_m;
  return wavelength_m / (2.0 * kPi) *
         std::atan2(amplitude * std::sin(phi), 1.0 + amplitude * std::cos(phi));
}

NlosErrors ComputeNlosErrors(const GnssNlos& config,
                             const EmbreeScene& scene,
                             const Eigen::Vector3d& antenna_world_m,
                             const std::vector<Eigen::Vector3d>& tracked_los,
                             const std::vector<Eigen::Vector3d>& clear_los) {
  NlosErrors out;
  if (!(config.max_reflector_distance_m > 0.0) || tracked_los.size() < 4) return out;
  std::vector<double> code(tracked_los.size(), 0.0), carrier(tracked_los.size(), 0.0);
  for (std::size_t i = 0; i < tracked_los.size(); ++i) {
    const Eigen::Vector3d& l = tracked_los[i];
    if (Contains(clear_los, l)) continue;
    const double cos_el = std::sqrt(std::max(0.0, 1.0 - l.z() * l.z()));
    if (cos_el < 1e-6) continue;  // at the zenith no vertical surface reflects towards us
    // The reflected ray reaches the antenna from the reflector at the satellite's elevation on
    // the opposite side: search along the mirror direction.
    const Eigen::Vector3d mirror(-l.x(), -l.y(), l.z());
    const std::optional<EmbreeScene::Hit> hit =
        scene.Intersect(antenna_world_m, mirror, 0.0, config.max_reflector_distance_m / cos_el);
    if (!hit) continue;
    const double excess_m = ReflectionExcessPath_m(hit->range_m * cos_el, std::asin(l.z()));
    code[i] = excess_m;
    carrier[i] = CarrierMultipathError_m(excess_m, config.reflection_amplitude, kL1Wavelength_m);
    ++out.reflected_sats;
  }
  if (out.reflected_sats == 0) return out;
  out.code_error_enu_m = ProjectRangeErrors(tracked_los, code);
  out.carrier_error_enu_m = ProjectRangeErrors(tracked_los, carrier);
  return out;
}

bool MarginalFixGeometry(const GnssConfig& config, int clear_sats, double pdop_clear) {
  return clear_sats < config.fixed_min_clear_sats + config.false_fix.marginal_sats ||
         pdop_clear > config.false_fix.marginal_pdop;
}

Eigen::Vector3d WrongFixOffset(const std::vector<Eigen::Vector3d>& clear_los,
                               double wavelength_m,
                               Rng* rng) {
  const std::size_t n = clear_los.size();
  if (n < 4) return Eigen::Vector3d::Zero();
  // The wrong integer that passes validation most easily: on the satellite of the highest
  // leverage h_kk = g_k^T (G^T G)^-1 g_k, whose error shows least in the residuals ((1 - h_kk) of
  // it remains) and moves the solution most.
  Eigen::Matrix4d normal = Eigen::Matrix4d::Zero();
  for (const Eigen::Vector3d& l : clear_los) {
    const Eigen::Vector4d g(-l.x(), -l.y(), -l.z(), 1.0);
    normal += g * g.transpose();
  }
  const Eigen::FullPivLU<Eigen::Matrix4d> lu(normal);
  if (lu.rank() < 4) return Eigen::Vector3d::Zero();
  std::size_t k = 0;
  double max_leverage = -1.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector4d g(-clear_los[i].x(), -clear_los[i].y(), -clear_los[i].z(), 1.0);
    const double leverage = g.dot(lu.solve(g));
    if (leverage > max_leverage) {
      max_leverage = leverage;
      k = i;
    }
  }
  const double sign = rng->Uniform() < 0.5 ? -1.0 : 1.0;
  std::vector<double> bias(n, 0.0);
  bias[k] = sign * wavelength_m;
  return ProjectRangeErrors(clear_los, bias);
}

// Wrong integer fixes (GnssFalseFix): may start at a (re)fix with marginal geometry; end when the
// receiver loses fixed, or at the re-check, which resets the ambiguities (the state drops to
// float and needs refix_cold_s of good sky again).
void UpdateFalseFix(const GnssConfig& cfg,
                    double t_s,
                    fusion::GnssStatus previous,
                    const GnssEpoch& epoch,
                    const std::vector<Eigen::Vector3d>& clear_los,
                    fusion::GnssStatus* next,
                    GnssState* state) {
  using fusion::GnssStatus;
  if (!(cfg.false_fix.probability > 0.0)) return;
  const bool refix = *next == GnssStatus::kFixed && previous != GnssStatus::kFixed;
  if (refix && MarginalFixGeometry(cfg, epoch.clear_sats, epoch.pdop_clear) &&
      state->event_rng.Uniform() < cfg.false_fix.probability) {
    state->false_fix = true;
    state->false_fix_start_t_s = t_s;
    state->false_fix_offset_enu_m =
        WrongFixOffset(clear_los, cfg.false_fix.wavelength_m, &state->event_rng);
  }
  if (!state->false_fix) return;
  if (*next != GnssStatus::kFixed) {
    state->false_fix = false;
  } else if (t_s - state->false_fix_start_t_s >= cfg.false_fix.recheck_s) {
    state->false_fix = false;
    state->ambiguities_valid = false;
    *next = GnssStatus::kFloat;
  }
}

double ReportedSigmaScale(const GnssConfig& cfg, fusion::GnssStatus status) {
  switch (status) {
    case fusion::GnssStatus::kFixed:
      return cfg.covariance_scale.fixed;
    case fusion::GnssStatus::kFloat:
      return cfg.covariance_scale.float_;
    default:
      return cfg.covariance_scale.single;
  }
}

}  // namespace sim
