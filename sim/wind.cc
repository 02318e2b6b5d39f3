// Wind sway: gust field, tree constants and the per-tree damped oscillators (see wind.h).
#include "sim/wind.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "common/units.h"
#include "sim/rng.h"

using glio::units::kPi;

namespace sim {
namespace {

constexpr double kAirDensity_kgpm3 = 1.225;  // ISO 2533 standard atmosphere at sea level
// The leader tapers from the trunk diameter towards the top; the cantilever stiffness uses the
// diameter half way up to the crown centre, with the leader assumed to taper linearly to 30 % of
// the trunk diameter at the tree top (an approximation of a tapered beam, Forests 2020 11:915).
constexpr double kTopDiameterFrac = 0.3;
constexpr std::size_t kMaxGustSamples = 4u << 20;

// Ornstein-Uhlenbeck samples with standard deviation sigma and correlation length length_m on a
// grid of spacing step_m (exact discretisation, started from the stationary distribution).
std::vector<float> OrnsteinUhlenbeck(
    std::size_t n, double sigma, double length_m, double step_m, Rng* rng) {
  std::vector<float> g(n);
  const double phi = std::exp(-step_m / length_m);
  const double drive = sigma * std::sqrt(std::max(0.0, 1.0 - phi * phi));
  double x = sigma * rng->Normal();
  for (std::size_t i = 0; i < n; ++i) {
    g[i] = static_cast<float>(x);
    x = phi * x + drive * rng->Normal();
  }
  return g;
}

float Sample(const std::vector<float>& g, double u) {
  if (g.empty()) return 0.0f;
  if (u <= 0.0) return g.front();
  const double last = static_cast<double>(g.size() - 1);
  if (u >= last) return g.back();
  const auto i = static_cast<std::size_t>(u);
  const float w = static_cast<float>(u - static_cast<double>(i));
  return (1.0f - w) * g[i] + w * g[i + 1];
}

Eigen::Vector2d DragForce(const TreeSway& tree, double cd, const Eigen::Vector2d& wind_mps) {
  return 0.5 * kAirDensity_kgpm3 * cd * tree.frontal_area_m2 * wind_mps.norm() * wind_mps;
}

}  // namespace

std::vector<std::string> Validate(const WindConfig& c) {
  std::vector<std::string> errors;
  if (!std::isfinite(c.direction_deg)) errors.push_back("wind.direction_deg must be finite");
  return errors;
}

WindModel::WindModel(const WindConfig& config,
                     const std::vector<worlds::Tree>& trees,
                     double duration_s,
                     std::uint64_t seed)
    : config_(config) {
  calm_ = (config.speed_mps <= 0.0 && config.gust_mps <= 0.0) || config.drag_coefficient <= 0.0;
  const double dir = config.direction_deg * kPi / 180.0;
  along_ = Eigen::Vector2d(std::cos(dir), std::sin(dir));
  trees_.reserve(trees.size());
  for (const worlds::Tree& t : trees) {
    TreeSway s;
    s.base_xy_m = t.base_m.head<2>();
    s.crown_height_m = 0.5 * (t.canopy_bottom_m + t.canopy_top_m);
    const double d0 = 2.0 * t.trunk_radius_m;
    const double frac = 0.5 * s.crown_height_m / std::max(t.canopy_top_m, 1e-3);
    const double d = d0 * (1.0 - (1.0 - kTopDiameterFrac) * frac);
    const double inertia_m4 = kPi * std::pow(d, 4) / 64.0;
    s.stiffness_npm =
        3.0 * config.wood_modulus_gpa * 1e9 * inertia_m4 / std::pow(s.crown_height_m, 3);
    s.mass_kg = config.crown_mass_kg;
    s.omega_radps = std::sqrt(s.stiffness_npm / s.mass_kg);
    // Elliptical silhouette of the crown: width 2 r, height top - bottom.
    s.frontal_area_m2 = kPi * t.canopy_radius_m * 0.5 * (t.canopy_top_m - t.canopy_bottom_m);
    trees_.push_back(s);
  }
  if (calm_ || trees_.empty()) return;

  // Gusts travel with the mean wind; with no mean wind, at their own 1-sigma speed.
  advect_mps_ = std::max(config.speed_mps, config.gust_mps);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const TreeSway& s : trees_) {
    const double a = along_.dot(s.base_xy_m);
    lo = std::min(lo, a);
    hi = std::max(hi, a);
  }
  xi0_m_ = lo - advect_mps_ * (duration_s + 1.0) - 1.0;
  const double span = hi + 1.0 - xi0_m_;
  dxi_m_ = std::min(0.05, config.gust_length_m / 10.0);
  if (span / dxi_m_ > static_cast<double>(kMaxGustSamples)) {
    dxi_m_ = span / static_cast<double>(kMaxGustSamples);
  }
  const auto n = static_cast<std::size_t>(std::ceil(span / dxi_m_)) + 2;
  Rng rng(seed);
  if (config.gust_mps > 0.0) {
    gust_u_ = OrnsteinUhlenbeck(n, config.gust_mps, config.gust_length_m, dxi_m_, &rng);
    gust_v_ = OrnsteinUhlenbeck(n, config.gust_mps, config.gust_length_m, dxi_m_, &rng);
  }
}

Eigen::Vector2d WindModel::WindAt(const Eigen::Vector2d& p_xy_m, double t_s) const {
  if (calm_) return Eigen::Vector2d::Zero();
  const double u = (along_.dot(p_xy_m) - advect_mps_ * t_s - xi0_m_) / dxi_m_;
  const Eigen::Vector2d across(-along_.y(), along_.x());
  return (config_.speed_mps + Sample(gust_u_, u)) * along_ + Sample(gust_v_, u) * across;
}

namespace {

void PushHistory(const WindModel& model, WindState* s) {
  std::vector<Eigen::Vector2f> tilt(s->x_m.size());
  for (std::size_t i = 0; i < tilt.size(); ++i) {
    const double h = model.trees()[i].crown_height_m;
    // Displacing the crown centre by +x turns the tree about +y; by +y, about -x.
    tilt[i] = Eigen::Vector2f(static_cast<float>(-s->x_m[i].y() / h),
                              static_cast<float>(s->x_m[i].x() / h));
  }
  s->history_t_s.push_back(s->t_s);
  s->history_tilt_rad.push_back(std::move(tilt));
  while (s->history_t_s.size() > 2 && s->history_t_s[1] < s->t_s - kWindHistory_s) {
    s->history_t_s.pop_front();
    s->history_tilt_rad.pop_front();
  }
}

}  // namespace

WindState MakeWindState(const WindModel& model) {
  WindState s;
  const std::size_t n = model.trees().size();
  s.x_m.assign(n, Eigen::Vector2d::Zero());
  s.v_mps.assign(n, Eigen::Vector2d::Zero());
  if (!model.calm()) {
    for (std::size_t i = 0; i < n; ++i) {
      const TreeSway& tree = model.trees()[i];
      s.x_m[i] =
          DragForce(tree, model.config().drag_coefficient, model.WindAt(tree.base_xy_m, 0.0)) /
          tree.stiffness_npm;
    }
  }
  PushHistory(model, &s);
  return s;
}

void AdvanceWind(const WindModel& model, double t_s, WindState* s) {
  if (model.calm()) {
    s->t_s = std::max(s->t_s, t_s);
    return;
  }
  const double cd = model.config().drag_coefficient;
  const double zeta = model.config().damping_ratio;
  while (s->t_s < t_s) {
    // Integration times are whole steps, whatever the query times.
    const double t_next = (std::floor(s->t_s / kWindStep_s + 1e-9) + 1.0) * kWindStep_s;
    const double dt = t_next - s->t_s;
    for (std::size_t i = 0; i < s->x_m.size(); ++i) {
      const TreeSway& tree = model.trees()[i];
      const Eigen::Vector2d force = DragForce(tree, cd, model.WindAt(tree.base_xy_m, s->t_s));
      const double w = tree.omega_radps;
      // Semi-implicit Euler: stable for omega * dt < 2 (omega * dt ~ 0.05 for orchard trees).
      const Eigen::Vector2d accel =
          force / tree.mass_kg - 2.0 * zeta * w * s->v_mps[i] - w * w * s->x_m[i];
      s->v_mps[i] += dt * accel;
      s->x_m[i] += dt * s->v_mps[i];
    }
    s->t_s = t_next;
    PushHistory(model, s);
  }
}

Eigen::Vector2d TreeTiltRad(const WindModel& model, const WindState& s, int tree, double t_s) {
  if (model.calm() || s.history_t_s.empty()) return Eigen::Vector2d::Zero();
  const auto i = static_cast<std::size_t>(tree);
  const auto& times = s.history_t_s;
  if (t_s <= times.front()) return s.history_tilt_rad.front()[i].cast<double>();
  if (t_s >= times.back()) return s.history_tilt_rad.back()[i].cast<double>();
  const auto it = std::upper_bound(times.begin(), times.end(), t_s);
  const auto k = static_cast<std::size_t>(it - times.begin());
  const double w = (t_s - times[k - 1]) / (times[k] - times[k - 1]);
  return ((1.0 - w) * s.history_tilt_rad[k - 1][i].cast<double>() +
          w * s.history_tilt_rad[k][i].cast<double>());
}

}  // namespace sim
