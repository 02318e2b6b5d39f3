// Canopy-degraded GNSS: the ray-cast sky view and the RTK receiver model (the synthetic
// constellation: sim/gnss_constellation.cc).
#include "sim/gnss.h"

#include <Eigen/Dense>
#include <GeographicLib/LocalCartesian.hpp>
#include <algorithm>
#include <cmath>
#include <string>

#include "common/units.h"
#include "sim/gnss_errors.h"

using glio::units::kDegToRad;

namespace sim {
namespace {

constexpr double kSkyRayLength_m = 1.0e4;  // far beyond any orchard
constexpr double kNoFixVariance_m2 = 1.0e6;

// One step of a stationary first-order Gauss-Markov process with standard deviation sigma and
// correlation time tau: x' = phi x + sigma sqrt(1 - phi^2) w, phi = exp(-dt / tau).
double GaussMarkovStep(double x, double sigma, double tau_s, double dt_s, Rng* rng) {
  const double phi = std::exp(-dt_s / tau_s);
  return phi * x + sigma * std::sqrt(std::max(0.0, 1.0 - phi * phi)) * rng->Normal();
}

void PropagateProcess(
    const GnssStateNoise& n, double dt_s, bool initialize, Eigen::Vector3d* e, Rng* rng) {
  const double sigma[3] = {n.sigma_h_m, n.sigma_h_m, n.sigma_v_m};
  for (int k = 0; k < 3; ++k) {
    (*e)[k] = initialize ? sigma[k] * rng->Normal()
                         : GaussMarkovStep((*e)[k], sigma[k], n.tau_s, dt_s, rng);
  }
}

}  // namespace

std::vector<std::string> Validate(const GnssConfig& c, double duration_s) {
  std::vector<std::string> errors;
  std::vector<GnssOutage> sorted = c.outages;
  std::sort(sorted.begin(), sorted.end(),
            [](const GnssOutage& a, const GnssOutage& b) { return a.start_s < b.start_s; });
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    const GnssOutage& o = sorted[i];
    if (o.start_s + o.duration_s > duration_s) {
      errors.push_back("gnss.outages: outage at " + std::to_string(o.start_s) + " s lasting " +
                       std::to_string(o.duration_s) + " s ends after duration_s (" +
                       std::to_string(duration_s) + " s)");
    }
    if (i > 0 && sorted[i - 1].start_s + sorted[i - 1].duration_s > o.start_s) {
      errors.push_back("gnss.outages: outages starting at " +
                       std::to_string(sorted[i - 1].start_s) + " s and " +
                       std::to_string(o.start_s) + " s overlap");
    }
  }
  if (c.fixed_min_clear_sats < c.float_min_clear_sats) {
    errors.push_back("gnss.fixed_min_clear_sats must be >= gnss.float_min_clear_sats (got " +
                     std::to_string(c.fixed_min_clear_sats) + " < " +
                     std::to_string(c.float_min_clear_sats) + ")");
  }
  if (c.fixed_max_pdop > c.float_max_pdop) {
    errors.push_back("gnss.fixed_max_pdop must be <= gnss.float_max_pdop (got " +
                     std::to_string(c.fixed_max_pdop) + " > " + std::to_string(c.float_max_pdop) +
                     ")");
  }
  if (c.refix_held_s > c.refix_cold_s) {
    errors.push_back("gnss.refix_held_s must be <= gnss.refix_cold_s (got " +
                     std::to_string(c.refix_held_s) + " > " + std::to_string(c.refix_cold_s) + ")");
  }
  if (!(c.fixed.sigma_h_m <= c.float_.sigma_h_m && c.float_.sigma_h_m <= c.single.sigma_h_m)) {
    errors.push_back("gnss: sigma_h_m must grow from fixed to float to single (got " +
                     std::to_string(c.fixed.sigma_h_m) + ", " + std::to_string(c.float_.sigma_h_m) +
                     ", " + std::to_string(c.single.sigma_h_m) + ")");
  }
  if (!(c.single.sigma_h_m > 0.0)) errors.push_back("gnss.single.sigma_h_m must be > 0");
  return errors;
}

GnssModel::GnssModel(const GnssConfig& config, const worlds::GeodeticOrigin& origin, Rng* rng)
    : config_(config),
      origin_(origin),
      constellation_(origin, rng),
      local_(std::make_shared<const GeographicLib::LocalCartesian>(
          origin.lat_deg, origin.lon_deg, origin.alt_m)) {}

bool GnssModel::InOutage(double t_s) const {
  for (const GnssOutage& o : config_.outages) {
    if (t_s >= o.start_s && t_s < o.start_s + o.duration_s) return true;
  }
  return false;
}

GnssStateNoise GnssModel::NoiseOf(fusion::GnssStatus status) const {
  switch (status) {
    case fusion::GnssStatus::kFixed:
      return config_.fixed;
    case fusion::GnssStatus::kFloat:
      return config_.float_;
    case fusion::GnssStatus::kSingle:
      return config_.single;
    case fusion::GnssStatus::kNone:
      break;
  }
  return GnssStateNoise{0.0, 0.0, 1.0};
}

void GnssModel::ToGeodetic(const Eigen::Vector3d& p_enu_m,
                           double* lat_deg,
                           double* lon_deg,
                           double* alt_m) const {
  local_->Reverse(p_enu_m.x(), p_enu_m.y(), p_enu_m.z(), *lat_deg, *lon_deg, *alt_m);
}

namespace {

// The satellites a receiver at the antenna sees and tracks.
struct SkyView {
  std::vector<Eigen::Vector3d> clear_los;    // no foliage in the way
  std::vector<Eigen::Vector3d> tracked_los;  // attenuated but above the tracking threshold
  double pdop_tracked = 0.0;
};

// Sky view: a ray to every satellite above the mask, through the scene as it stands at t_s;
// the ground, wood or a structure blocks the signal. Porous shells: each leaf layer crossed
// costs canopy_loss_db. Volumetric crowns: foliage_loss_db_per_m per metre of crown crossed.
// Fills the epoch's satellite counts, blocked fraction and clear-sky PDOP.
SkyView LookAtTheSky(const GnssModel& model,
                     const EmbreeScene& scene,
                     double t_s,
                     const Eigen::Vector3d& antenna_world_m,
                     GnssEpoch* epoch) {
  const GnssConfig& cfg = model.config();
  SkyView view;
  const int max_crossings =
      cfg.canopy_loss_db > 0.0
          ? static_cast<int>(std::floor(cfg.max_tracking_loss_db / cfg.canopy_loss_db)) + 1
          : 1000;
  const std::vector<GnssSkyPosition> sky =
      model.constellation().SkyAt(t_s, cfg.elevation_mask_deg * kDegToRad);
  for (const GnssSkyPosition& sat : sky) {
    if (scene.volumetric()) {
      const double foliage_m =
          scene.FoliagePathM(antenna_world_m, sat.los_enu, kSkyRayLength_m, t_s);
      if (foliage_m < 0.0) continue;
      const double loss_db = cfg.foliage_loss_db_per_m * foliage_m;
      if (loss_db > cfg.max_tracking_loss_db) continue;
      view.tracked_los.push_back(sat.los_enu);
      if (loss_db <= cfg.foliage_clear_max_loss_db) view.clear_los.push_back(sat.los_enu);
      continue;
    }
    const int crossings = scene.CountCanopyCrossings(antenna_world_m, sat.los_enu, kSkyRayLength_m,
                                                     max_crossings, t_s);
    if (crossings < 0) continue;
    if (crossings * cfg.canopy_loss_db > cfg.max_tracking_loss_db) continue;
    view.tracked_los.push_back(sat.los_enu);
    if (crossings == 0) view.clear_los.push_back(sat.los_enu);
  }
  epoch->above_mask_sats = static_cast<int>(sky.size());
  epoch->visible_sats = static_cast<int>(view.tracked_los.size());
  epoch->clear_sats = static_cast<int>(view.clear_los.size());
  epoch->blocked_fraction = sky.empty() ? 1.0
                                        : 1.0 - static_cast<double>(view.clear_los.size()) /
                                                    static_cast<double>(sky.size());
  epoch->pdop_clear = PositionDop(view.clear_los);
  view.pdop_tracked = PositionDop(view.tracked_los);
  return view;
}

// Error processes run every epoch, whatever the state. Returns the time step.
double PropagateErrors(const GnssConfig& cfg, double t_s, GnssState* state, Rng* rng) {
  const double dt_s = std::isnan(state->last_t_s) ? 0.0 : std::max(0.0, t_s - state->last_t_s);
  const bool init = !state->errors_initialized;
  PropagateProcess(cfg.fixed, dt_s, init, &state->error_fixed_m, rng);
  PropagateProcess(cfg.float_, dt_s, init, &state->error_float_m, rng);
  PropagateProcess(cfg.single, dt_s, init, &state->error_single_m, rng);
  PropagateProcess(GnssStateNoise{1.0, 1.0, cfg.multipath_tau_s}, dt_s, init,
                   &state->multipath_unit, rng);
  state->errors_initialized = true;
  state->last_t_s = t_s;
  return dt_s;
}

// Receiver state machine: the solution status of this epoch (a false fix included).
fusion::GnssStatus StepReceiverState(const GnssModel& model,
                                     double t_s,
                                     double dt_s,
                                     const GnssEpoch& epoch,
                                     const SkyView& view,
                                     GnssState* state) {
  using fusion::GnssStatus;
  const GnssConfig& cfg = model.config();
  const bool fix_ok =
      epoch.clear_sats >= cfg.fixed_min_clear_sats && epoch.pdop_clear <= cfg.fixed_max_pdop;
  const bool float_ok =
      epoch.clear_sats >= cfg.float_min_clear_sats && epoch.pdop_clear <= cfg.float_max_pdop;
  const bool single_ok = epoch.visible_sats >= 4 && view.pdop_tracked <= cfg.single_max_pdop;
  const GnssStatus previous = state->status;
  GnssStatus next = GnssStatus::kNone;
  if (model.InOutage(t_s) || !single_ok) {
    // Every carrier loses lock: the ambiguities are gone.
    next = GnssStatus::kNone;
    state->ambiguities_valid = false;
  } else if (fix_ok) {
    if (previous == GnssStatus::kFixed) {
      next = GnssStatus::kFixed;
    } else {
      state->converge_s = state->fix_conditions_prev ? state->converge_s + dt_s : 0.0;
      const bool held =
          state->ambiguities_valid && t_s - state->fix_lost_t_s <= cfg.ambiguity_hold_s;
      const double required_s = held ? cfg.refix_held_s : cfg.refix_cold_s;
      next = state->converge_s >= required_s ? GnssStatus::kFixed : GnssStatus::kFloat;
    }
  } else {
    next = float_ok ? GnssStatus::kFloat : GnssStatus::kSingle;
  }
  UpdateFalseFix(cfg, t_s, previous, epoch, view.clear_los, &next, state);
  if (previous == GnssStatus::kFixed && next != GnssStatus::kFixed) state->fix_lost_t_s = t_s;
  if (next == GnssStatus::kFixed) {
    state->ambiguities_valid = true;
    state->converge_s = 0.0;
  }
  state->fix_conditions_prev = fix_ok && next != GnssStatus::kNone;
  state->status = next;
  return next;
}

// The reported solution of a status other than none: its error (the state's process, multipath,
// NLOS, a false fix), the geodetic position and the covariance the receiver reports.
void ReportSolution(const GnssModel& model,
                    const EmbreeScene& scene,
                    const Eigen::Vector3d& antenna_world_m,
                    const SkyView& view,
                    const GnssState& state,
                    GnssEpoch* epoch) {
  using fusion::GnssStatus;
  const GnssConfig& cfg = model.config();
  const GnssStatus next = epoch->fix.status;
  const GnssStateNoise noise = model.NoiseOf(next);
  const Eigen::Vector3d& process = next == GnssStatus::kFixed   ? state.error_fixed_m
                                   : next == GnssStatus::kFloat ? state.error_float_m
                                                                : state.error_single_m;
  // Multipath: NLOS reflections off the trunks and crowns when that model is on (the receiver
  // does not know them: they stay out of its covariance); otherwise the blocked-fraction model,
  // which the receiver accounts for.
  const bool nlos_on = cfg.nlos.max_reflector_distance_m > 0.0;
  const double multipath_sigma_m = nlos_on ? 0.0
                                           : epoch->blocked_fraction * cfg.multipath_sigma_m *
                                                 noise.sigma_h_m / cfg.single.sigma_h_m;
  epoch->error_enu_m = process + multipath_sigma_m * state.multipath_unit;
  if (nlos_on) {
    const NlosErrors nlos =
        ComputeNlosErrors(cfg.nlos, scene, antenna_world_m, view.tracked_los, view.clear_los);
    epoch->nlos_sats = nlos.reflected_sats;
    epoch->nlos_error_enu_m =
        next == GnssStatus::kFixed ? nlos.carrier_error_enu_m : nlos.code_error_enu_m;
    epoch->error_enu_m += epoch->nlos_error_enu_m;
  }
  if (state.false_fix) {
    epoch->false_fix = true;
    epoch->false_fix_offset_enu_m = state.false_fix_offset_enu_m;
    epoch->error_enu_m += state.false_fix_offset_enu_m;
  }
  const Eigen::Vector3d reported = antenna_world_m + epoch->error_enu_m;
  model.ToGeodetic(reported, &epoch->fix.lat_deg, &epoch->fix.lon_deg, &epoch->fix.alt_m);
  // The reported covariance: the state's sigma (and the modelled multipath), scaled by the
  // receiver's optimism (covariance_scale, 1 = honest).
  const double mp2 = multipath_sigma_m * multipath_sigma_m;
  const double scale = ReportedSigmaScale(cfg, next);
  epoch->fix.position_cov_enu_m2 =
      (scale * scale) * Eigen::Vector3d(noise.sigma_h_m * noise.sigma_h_m + mp2,
                                        noise.sigma_h_m * noise.sigma_h_m + mp2,
                                        noise.sigma_v_m * noise.sigma_v_m + mp2)
                            .asDiagonal()
                            .toDenseMatrix();
}

}  // namespace

GnssEpoch SimulateGnssEpoch(const GnssModel& model,
                            const EmbreeScene& scene,
                            double t_s,
                            const Eigen::Vector3d& antenna_world_m,
                            GnssState* state,
                            Rng* rng) {
  GnssEpoch epoch;
  epoch.antenna_world_m = antenna_world_m;
  epoch.fix.t_s = t_s;
  const SkyView view = LookAtTheSky(model, scene, t_s, antenna_world_m, &epoch);
  const double dt_s = PropagateErrors(model.config(), t_s, state, rng);
  const fusion::GnssStatus next = StepReceiverState(model, t_s, dt_s, epoch, view, state);
  epoch.true_state = next;
  epoch.fix.status = next;
  epoch.fix.num_sats = epoch.visible_sats;
  if (next == fusion::GnssStatus::kNone) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    epoch.fix.lat_deg = epoch.fix.lon_deg = epoch.fix.alt_m = nan;
    epoch.fix.position_cov_enu_m2 = kNoFixVariance_m2 * Eigen::Matrix3d::Identity();
    epoch.error_enu_m.setZero();
    return epoch;
  }
  ReportSolution(model, scene, antenna_world_m, view, *state, &epoch);
  return epoch;
}

}  // namespace sim
