// The synthetic GNSS constellation of the canopy-degraded GNSS model (sim/gnss.cc) and the
// position dilution of precision of a satellite geometry.
//
// Orbits: circular Keplerian orbits with the nominal GPS and BeiDou (BDS-3) constellation
// parameters (GPS SPS Performance Standard; BeiDou ICD open service): GPS 26 559.7 km, 55 deg,
// six planes; BDS MEO 27 906 km, 55 deg, Walker 24/3/1; BDS IGSO and GEO at 42 164 km.
#include <Eigen/Dense>
#include <GeographicLib/Geocentric.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include "common/units.h"
#include "sim/gnss.h"

using glio::units::kDegToRad;
using glio::units::kPi;

namespace sim {
namespace {

constexpr double kEarthMu_m3ps2 = 3.986004418e14;  // WGS 84
constexpr double kEarthRate_radps = 7.2921151467e-5;
constexpr double kGpsRadius_m = 26559.7e3;
constexpr double kBdsMeoRadius_m = 27906.1e3;
constexpr double kGeoRadius_m = 42164.2e3;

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

}  // namespace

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

}  // namespace sim
