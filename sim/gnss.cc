// Canopy-degraded GNSS: synthetic constellation, ray-cast sky view and the RTK receiver model.
//
// Orbits: circular Keplerian orbits with the nominal GPS and BeiDou (BDS-3) constellation
// parameters (GPS SPS Performance Standard; BeiDou ICD open service): GPS 26 559.7 km, 55 deg,
// six planes; BDS MEO 27 906 km, 55 deg, Walker 24/3/1; BDS IGSO and GEO at 42 164 km.
#include "sim/gnss.h"

#include <Eigen/Dense>
#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <algorithm>
#include <cmath>
#include <string>

#include "common/units.h"
#include "sim/gnss_errors.h"

using glio::units::kDegToRad;
using glio::units::kPi;

namespace sim {
namespace {

constexpr double kEarthMu_m3ps2 = 3.986004418e14;  // WGS 84
constexpr double kEarthRate_radps = 7.2921151467e-5;
constexpr double kGpsRadius_m = 26559.7e3;
constexpr double kBdsMeoRadius_m = 27906.1e3;
constexpr double kGeoRadius_m = 42164.2e3;
constexpr double kSkyRayLength_m = 1.0e4;  // far beyond any orchard
constexpr double kNoFixVariance_m2 = 1.0e6;

double MeanMotion(double radius_m) { return std::sqrt(kEarthMu_m3ps2 / std::pow(radius_m, 3)); }

GnssSatellite MakeSatellite(GnssSystem system,
                            int prn,
                            double radius_m,
                            double inclination_rad,
                            double raan_rad,
                            double arg_latitude_rad,
                            double mean_motion_radps) {
  GnssSatellite s;
  s.system = system;
  s.prn = prn;
  s.radius_m = radius_m;
  s.inclination_rad = inclination_rad;
  s.raan_rad = raan_rad;
  s.arg_latitude_rad = arg_latitude_rad;
  s.mean_motion_radps = mean_motion_radps;
  return s;
}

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

GnssConstellation::GnssConstellation(const worlds::GeodeticOrigin& origin, Rng* rng) {
  // Receiver position and the ECEF -> ENU rotation at the orchard origin.
  const GeographicLib::Geocentric& earth = GeographicLib::Geocentric::WGS84();
  std::vector<double> M(9);
  double x, y, z;
  earth.Forward(origin.lat_deg, origin.lon_deg, origin.alt_m, x, y, z, M);
  origin_ecef_m_ = Eigen::Vector3d(x, y, z);
  // M maps ENU to ECEF (row-major); its transpose maps ECEF to ENU.
  Eigen::Matrix3d R_ecef_enu;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R_ecef_enu(r, c) = M[static_cast<std::size_t>(3 * r + c)];
  }
  R_enu_ecef_ = R_ecef_enu.transpose();
  epoch_s_ = rng->Uniform(0.0, 86400.0);

  // GPS: six planes 60 deg apart, four satellites each, neighbouring planes phased by 15 deg.
  const double gps_raan0 = rng->Uniform(0.0, 2.0 * kPi);
  const double gps_n = MeanMotion(kGpsRadius_m);
  int prn = 1;
  for (int plane = 0; plane < 6; ++plane) {
    for (int k = 0; k < 4; ++k) {
      const double phase =
          (90.0 * k + 15.0 * plane) * kDegToRad + rng->Uniform(-10.0, 10.0) * kDegToRad;
      satellites_.push_back(MakeSatellite(GnssSystem::kGps, prn++, kGpsRadius_m, 55.0 * kDegToRad,
                                          gps_raan0 + plane * 60.0 * kDegToRad, phase, gps_n));
    }
  }
  // BeiDou MEO: Walker 24/3/1.
  const double bds_raan0 = rng->Uniform(0.0, 2.0 * kPi);
  const double bds_n = MeanMotion(kBdsMeoRadius_m);
  prn = 1;
  for (int plane = 0; plane < 3; ++plane) {
    for (int k = 0; k < 8; ++k) {
      const double phase =
          (45.0 * k + 15.0 * plane) * kDegToRad + rng->Uniform(-5.0, 5.0) * kDegToRad;
      satellites_.push_back(MakeSatellite(GnssSystem::kBeidou, prn++, kBdsMeoRadius_m,
                                          55.0 * kDegToRad, bds_raan0 + plane * 120.0 * kDegToRad,
                                          phase, bds_n));
    }
  }
  // Geosynchronous satellites turn with the Earth: in the Earth-fixed frame a GEO stays at
  // longitude u - theta = u0, and an IGSO's ascending node stays at raan + u0.
  for (int k = 0; k < 3; ++k) {
    const double u0 = 120.0 * k * kDegToRad;
    satellites_.push_back(MakeSatellite(GnssSystem::kBeidou, prn++, kGeoRadius_m, 55.0 * kDegToRad,
                                        118.0 * kDegToRad - u0, u0, kEarthRate_radps));
  }
  for (double lon_deg : {58.75, 80.0, 110.5, 140.0, 160.0}) {
    satellites_.push_back(MakeSatellite(GnssSystem::kBeidou, prn++, kGeoRadius_m, 0.0, 0.0,
                                        lon_deg * kDegToRad, kEarthRate_radps));
  }
}

std::vector<GnssSkyPosition> GnssConstellation::SkyAt(double t_s, double elevation_mask_rad) const {
  const double T = epoch_s_ + t_s;
  const double theta = kEarthRate_radps * T;
  const Eigen::Matrix3d R_ecef_eci = Eigen::AngleAxisd(-theta, Eigen::Vector3d::UnitZ()).matrix();
  std::vector<GnssSkyPosition> sky;
  for (std::size_t i = 0; i < satellites_.size(); ++i) {
    const GnssSatellite& s = satellites_[i];
    const double u = s.arg_latitude_rad + s.mean_motion_radps * T;
    const double cu = std::cos(u), su = std::sin(u);
    const double cO = std::cos(s.raan_rad), sO = std::sin(s.raan_rad);
    const double ci = std::cos(s.inclination_rad), si = std::sin(s.inclination_rad);
    const Eigen::Vector3d p_eci =
        s.radius_m * Eigen::Vector3d(cO * cu - sO * su * ci, sO * cu + cO * su * ci, su * si);
    const Eigen::Vector3d los = R_enu_ecef_ * (R_ecef_eci * p_eci - origin_ecef_m_);
    const Eigen::Vector3d los_unit = los.normalized();
    const double elevation = std::asin(std::clamp(los_unit.z(), -1.0, 1.0));
    if (elevation < elevation_mask_rad) continue;
    GnssSkyPosition p;
    p.satellite = static_cast<int>(i);
    p.los_enu = los_unit;
    p.elevation_rad = elevation;
    p.azimuth_rad = std::atan2(los_unit.x(), los_unit.y());
    sky.push_back(p);
  }
  return sky;
}

double PositionDop(const std::vector<Eigen::Vector3d>& los_enu) {
  const double kInf = std::numeric_limits<double>::infinity();
  if (los_enu.size() < 4) return kInf;
  Eigen::Matrix4d normal = Eigen::Matrix4d::Zero();
  for (const Eigen::Vector3d& l : los_enu) {
    const Eigen::Vector4d g(-l.x(), -l.y(), -l.z(), 1.0);
    normal += g * g.transpose();
  }
  const Eigen::FullPivLU<Eigen::Matrix4d> lu(normal);
  if (lu.rank() < 4) return kInf;
  const Eigen::Matrix4d Q = lu.inverse();
  const double pdop2 = Q(0, 0) + Q(1, 1) + Q(2, 2);
  return pdop2 > 0.0 ? std::sqrt(pdop2) : kInf;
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

GnssEpoch SimulateGnssEpoch(const GnssModel& model,
                            const EmbreeScene& scene,
                            double t_s,
                            const Eigen::Vector3d& antenna_world_m,
                            GnssState* state,
                            Rng* rng) {
  using fusion::GnssStatus;
  const GnssConfig& cfg = model.config();
  GnssEpoch epoch;
  epoch.antenna_world_m = antenna_world_m;
  epoch.fix.t_s = t_s;

  // Sky view: a ray to every satellite above the mask, through the scene as it stands at t_s;
  // the ground, wood or a structure blocks the signal. Porous shells: each leaf layer crossed
  // costs canopy_loss_db. Volumetric crowns: foliage_loss_db_per_m per metre of crown crossed.
  const int max_crossings =
      cfg.canopy_loss_db > 0.0
          ? static_cast<int>(std::floor(cfg.max_tracking_loss_db / cfg.canopy_loss_db)) + 1
          : 1000;
  std::vector<Eigen::Vector3d> clear_los, tracked_los;
  const std::vector<GnssSkyPosition> sky =
      model.constellation().SkyAt(t_s, cfg.elevation_mask_deg * kDegToRad);
  for (const GnssSkyPosition& sat : sky) {
    if (scene.volumetric()) {
      const double foliage_m =
          scene.FoliagePathM(antenna_world_m, sat.los_enu, kSkyRayLength_m, t_s);
      if (foliage_m < 0.0) continue;
      const double loss_db = cfg.foliage_loss_db_per_m * foliage_m;
      if (loss_db > cfg.max_tracking_loss_db) continue;
      tracked_los.push_back(sat.los_enu);
      if (loss_db <= cfg.foliage_clear_max_loss_db) clear_los.push_back(sat.los_enu);
      continue;
    }
    const int crossings = scene.CountCanopyCrossings(antenna_world_m, sat.los_enu, kSkyRayLength_m,
                                                     max_crossings, t_s);
    if (crossings < 0) continue;
    if (crossings * cfg.canopy_loss_db > cfg.max_tracking_loss_db) continue;
    tracked_los.push_back(sat.los_enu);
    if (crossings == 0) clear_los.push_back(sat.los_enu);
  }
  epoch.above_mask_sats = static_cast<int>(sky.size());
  epoch.visible_sats = static_cast<int>(tracked_los.size());
  epoch.clear_sats = static_cast<int>(clear_los.size());
  epoch.blocked_fraction =
      sky.empty() ? 1.0 : 1.0 - static_cast<double>(clear_los.size()) / sky.size();
  epoch.pdop_clear = PositionDop(clear_los);
  const double pdop_tracked = PositionDop(tracked_los);

  // Error processes run every epoch, whatever the state.
  const double dt_s = std::isnan(state->last_t_s) ? 0.0 : std::max(0.0, t_s - state->last_t_s);
  const bool init = !state->errors_initialized;
  PropagateProcess(cfg.fixed, dt_s, init, &state->error_fixed_m, rng);
  PropagateProcess(cfg.float_, dt_s, init, &state->error_float_m, rng);
  PropagateProcess(cfg.single, dt_s, init, &state->error_single_m, rng);
  PropagateProcess(GnssStateNoise{1.0, 1.0, cfg.multipath_tau_s}, dt_s, init,
                   &state->multipath_unit, rng);
  state->errors_initialized = true;
  state->last_t_s = t_s;

  // Receiver state machine.
  const bool fix_ok =
      epoch.clear_sats >= cfg.fixed_min_clear_sats && epoch.pdop_clear <= cfg.fixed_max_pdop;
  const bool float_ok =
      epoch.clear_sats >= cfg.float_min_clear_sats && epoch.pdop_clear <= cfg.float_max_pdop;
  const bool single_ok = epoch.visible_sats >= 4 && pdop_tracked <= cfg.single_max_pdop;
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
  UpdateFalseFix(cfg, t_s, previous, epoch, clear_los, &next, state);
  if (previous == GnssStatus::kFixed && next != GnssStatus::kFixed) state->fix_lost_t_s = t_s;
  if (next == GnssStatus::kFixed) {
    state->ambiguities_valid = true;
    state->converge_s = 0.0;
  }
  state->fix_conditions_prev = fix_ok && next != GnssStatus::kNone;
  state->status = next;
  epoch.true_state = next;

  // Reported solution.
  epoch.fix.status = next;
  epoch.fix.num_sats = epoch.visible_sats;
  if (next == GnssStatus::kNone) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    epoch.fix.lat_deg = epoch.fix.lon_deg = epoch.fix.alt_m = nan;
    epoch.fix.position_cov_enu_m2 = kNoFixVariance_m2 * Eigen::Matrix3d::Identity();
    epoch.error_enu_m.setZero();
    return epoch;
  }
  const GnssStateNoise noise = model.NoiseOf(next);
  const Eigen::Vector3d& process = next == GnssStatus::kFixed   ? state->error_fixed_m
                                   : next == GnssStatus::kFloat ? state->error_float_m
                                                                : state->error_single_m;
  // Multipath: NLOS reflections off the trunks and crowns when that model is on (the receiver
  // does not know them: they stay out of its covariance); otherwise the blocked-fraction model,
  // which the receiver accounts for.
  const bool nlos_on = cfg.nlos.max_reflector_distance_m > 0.0;
  const double multipath_sigma_m = nlos_on ? 0.0
                                           : epoch.blocked_fraction * cfg.multipath_sigma_m *
                                                 noise.sigma_h_m / cfg.single.sigma_h_m;
  epoch.error_enu_m = process + multipath_sigma_m * state->multipath_unit;
  if (nlos_on) {
    const NlosErrors nlos =
        ComputeNlosErrors(cfg.nlos, scene, antenna_world_m, tracked_los, clear_los);
    epoch.nlos_sats = nlos.reflected_sats;
    epoch.nlos_error_enu_m =
        next == GnssStatus::kFixed ? nlos.carrier_error_enu_m : nlos.code_error_enu_m;
    epoch.error_enu_m += epoch.nlos_error_enu_m;
  }
  if (state->false_fix) {
    epoch.false_fix = true;
    epoch.false_fix_offset_enu_m = state->false_fix_offset_enu_m;
    epoch.error_enu_m += state->false_fix_offset_enu_m;
  }
  const Eigen::Vector3d reported = antenna_world_m + epoch.error_enu_m;
  model.ToGeodetic(reported, &epoch.fix.lat_deg, &epoch.fix.lon_deg, &epoch.fix.alt_m);
  // The reported covariance: the state's sigma (and the modelled multipath), scaled by the
  // receiver's optimism (covariance_scale, 1 = honest).
  const double mp2 = multipath_sigma_m * multipath_sigma_m;
  const double scale = ReportedSigmaScale(cfg, next);
  epoch.fix.position_cov_enu_m2 =
      (scale * scale) * Eigen::Vector3d(noise.sigma_h_m * noise.sigma_h_m + mp2,
                                        noise.sigma_h_m * noise.sigma_h_m + mp2,
                                        noise.sigma_v_m * noise.sigma_v_m + mp2)
                            .asDiagonal()
                            .toDenseMatrix();
  return epoch;
}

}  // namespace sim
