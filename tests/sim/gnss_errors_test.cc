// Tests the receiver errors of sim/gnss_errors.h and their use in SimulateGnssEpoch: least-squares
// projection of range errors, NLOS excess path off a vertical reflector (grows with its distance,
// zero under a clear sky), the bounded carrier error, wrong integer fixes reported as `fixed`
// with their offset, and the optimistic covariance.
#include "sim/gnss_errors.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/units.h"
#include "test_meshes.h"

using glio::units::kDegToRad;

namespace sim {
namespace {

using fusion::GnssStatus;
using sim_test::AddQuad;
using sim_test::Ground;

Eigen::Vector3d Los(double azimuth_deg, double elevation_deg) {
  const double az = azimuth_deg * kDegToRad, el = elevation_deg * kDegToRad;
  return {std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), std::sin(el)};
}

// Eight satellites around the sky; the last one low in the south.
std::vector<Eigen::Vector3d> Sky() {
  return {Los(0, 70),   Los(45, 40),  Los(100, 25), Los(150, 55),
          Los(220, 35), Los(270, 20), Los(320, 45), Los(180, 30)};
}

// A vertical wall north of the origin at y = distance_m.
worlds::Mesh NorthWall(float distance_m) {
  worlds::Mesh m;
  const float y = distance_m;
  AddQuad(&m, {-100, y, -5}, {100, y, -5}, {100, y, 60}, {-100, y, 60});
  return m;
}

TEST(GnssErrorsTest, CommonRangeErrorGoesIntoTheClockOnly) {
  const std::vector<Eigen::Vector3d> sky = Sky();
  EXPECT_LT(ProjectRangeErrors(sky, std::vector<double>(sky.size(), 3.0)).norm(), 1e-9);
  std::vector<double> one(sky.size(), 0.0);
  one.back() = 1.0;
  EXPECT_GT(ProjectRangeErrors(sky, one).norm(), 0.1);
  // Linear in the errors.
  std::vector<double> two = one;
  two.back() = 2.0;
  EXPECT_LT((ProjectRangeErrors(sky, two) - 2.0 * ProjectRangeErrors(sky, one)).norm(), 1e-12);
  EXPECT_EQ(ProjectRangeErrors({Los(0, 50), Los(90, 50), Los(180, 50)}, {1, 0, 0}),
            Eigen::Vector3d::Zero());
}

TEST(GnssErrorsTest, CarrierErrorIsBoundedByAQuarterWavelength) {
  double max_err = 0.0;
  for (double excess = 0.0; excess < 3.0; excess += 0.0005) {
    const double e = CarrierMultipathError_m(excess, 0.99, kL1Wavelength_m);
    ASSERT_LE(std::abs(e), kL1Wavelength_m / 4.0 + 1e-12) << "excess " << excess;
    max_err = std::max(max_err, std::abs(e));
  }
  EXPECT_GT(max_err, 0.9 * kL1Wavelength_m / 4.0);
  EXPECT_EQ(CarrierMultipathError_m(1.0, 0.0, kL1Wavelength_m), 0.0);
  EXPECT_NEAR(ReflectionExcessPath_m(5.0, 60.0 * kDegToRad), 5.0, 1e-12);
}

TEST(GnssErrorsTest, NlosBiasGrowsWithTheReflectorDistanceAndIsZeroUnderAClearSky) {
  const std::vector<Eigen::Vector3d> tracked = Sky();
  // The southern satellite's direct ray is blocked; the others are clear.
  const std::vector<Eigen::Vector3d> clear(tracked.begin(), tracked.end() - 1);
  GnssNlos config;
  config.max_reflector_distance_m = 50.0;
  const Eigen::Vector3d antenna(0, 0, 1);
  double last_norm = 0.0;
  for (float d : {2.0f, 4.0f, 8.0f, 16.0f}) {
    const EmbreeScene scene(worlds::Mesh{}, NorthWall(d), worlds::Mesh{});
    const NlosErrors e = ComputeNlosErrors(config, scene, antenna, tracked, clear);
    ASSERT_EQ(e.reflected_sats, 1) << "d " << d;
    std::vector<double> bias(tracked.size(), 0.0);
    bias.back() = 2.0 * d * std::cos(30.0 * kDegToRad);  // 2 d cos(el)
    EXPECT_LT((e.code_error_enu_m - ProjectRangeErrors(tracked, bias)).norm(), 1e-4) << "d " << d;
    EXPECT_GT(e.code_error_enu_m.norm(), last_norm) << "d " << d;
    last_norm = e.code_error_enu_m.norm();
    bias.back() =
        CarrierMultipathError_m(bias.back(), config.reflection_amplitude, kL1Wavelength_m);
    EXPECT_LT((e.carrier_error_enu_m - ProjectRangeErrors(tracked, bias)).norm(), 1e-4);
    EXPECT_LT(e.carrier_error_enu_m.norm(), 0.1);  // carrier errors stay centimetric
    // A clear sky, a reflector beyond the search distance, or the model off: no NLOS error.
    EXPECT_EQ(ComputeNlosErrors(config, scene, antenna, tracked, tracked).reflected_sats, 0);
    GnssNlos near = config;
    near.max_reflector_distance_m = d - 0.5;
    EXPECT_EQ(ComputeNlosErrors(near, scene, antenna, tracked, clear).code_error_enu_m,
              Eigen::Vector3d::Zero());
    EXPECT_EQ(ComputeNlosErrors(GnssNlos{}, scene, antenna, tracked, clear).reflected_sats, 0);
  }
}

TEST(GnssErrorsTest, WrongFixIsOneCycleOnTheSatelliteOfHighestLeverage) {
  const std::vector<Eigen::Vector3d> sky = Sky();
  Eigen::Matrix4d normal = Eigen::Matrix4d::Zero();
  for (const Eigen::Vector3d& l : sky) {
    const Eigen::Vector4d g(-l.x(), -l.y(), -l.z(), 1.0);
    normal += g * g.transpose();
  }
  std::size_t k_max = 0;
  double h_max = 0.0;
  for (std::size_t k = 0; k < sky.size(); ++k) {
    const Eigen::Vector4d g(-sky[k].x(), -sky[k].y(), -sky[k].z(), 1.0);
    const double h = g.dot(normal.inverse() * g);
    if (h > h_max) {
      h_max = h;
      k_max = k;
    }
  }
  std::vector<double> cycle(sky.size(), 0.0);
  cycle[k_max] = 0.8619;
  const Eigen::Vector3d expected = ProjectRangeErrors(sky, cycle);
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    Rng rng(seed);
    const Eigen::Vector3d offset = WrongFixOffset(sky, 0.8619, &rng);
    EXPECT_LT(std::min((offset - expected).norm(), (offset + expected).norm()), 1e-12);
  }
  Rng rng(1);
  EXPECT_EQ(WrongFixOffset({Los(0, 50), Los(90, 50), Los(180, 50)}, 0.19, &rng),
            Eigen::Vector3d::Zero());
}

// An open-sky receiver that loses everything over [5, 6) s and refixes refix_cold_s later.
std::vector<GnssEpoch> RunAfterOutage(const GnssConfig& base, double until_s) {
  GnssConfig config = base;
  config.outages = {{5.0, 1.0}};
  const EmbreeScene scene(Ground(), {}, {});
  Rng rng(31);
  const GnssModel model(config, worlds::GeodeticOrigin{34.25, 108.07, 450.0}, &rng);
  GnssState state;
  state.event_rng = Rng(77);
  std::vector<GnssEpoch> out;
  for (int k = 0; k / 10.0 <= until_s; ++k) {
    out.push_back(
        SimulateGnssEpoch(model, scene, k / 10.0, Eigen::Vector3d(0, 0, 1), &state, &rng));
  }
  return out;
}

TEST(GnssErrorsTest, AWrongFixIsReportedFixedWithItsOffsetUntilTheRecheck) {
  GnssConfig config;
  config.false_fix.probability = 1.0;
  config.false_fix.marginal_sats = 40;  // every geometry is marginal
  config.false_fix.recheck_s = 5.0;
  const std::vector<GnssEpoch> l1 = RunAfterOutage(config, 50.0);
  // The first fix after the outage, refix_cold_s after the sky is back.
  std::size_t k = 0;
  while (k < l1.size() && !(l1[k].fix.t_s > 6.0 && l1[k].fix.status == GnssStatus::kFixed)) ++k;
  ASSERT_LT(k, l1.size());
  const double refix_s = l1[k].fix.t_s;
  EXPECT_NEAR(refix_s, 6.0 + config.refix_cold_s, 0.15);
  int wrong = 0;
  for (const GnssEpoch& e : l1) {
    const double t = e.fix.t_s;
    const bool expected = t >= refix_s - 1e-9 && t < refix_s + config.false_fix.recheck_s - 1e-9;
    ASSERT_EQ(e.false_fix, expected) << "t " << t;
    if (e.false_fix) {
      ++wrong;
      EXPECT_EQ(e.fix.status, GnssStatus::kFixed) << "t " << t;
      EXPECT_NEAR(e.fix.position_cov_enu_m2(0, 0), config.fixed.sigma_h_m * config.fixed.sigma_h_m,
                  1e-12);
      EXPECT_EQ(e.false_fix_offset_enu_m, l1[k].false_fix_offset_enu_m);
      // The rest of the error is the fixed solution's centimetres.
      EXPECT_LT((e.error_enu_m - e.false_fix_offset_enu_m).norm(), 0.1) << "t " << t;
      EXPECT_GT(e.false_fix_offset_enu_m.norm(), 0.01);
    }
    // Detected at the re-check: float, and a cold refix later.
    if (t >= refix_s + config.false_fix.recheck_s - 1e-9 && t < 50.0) {
      EXPECT_EQ(e.fix.status, GnssStatus::kFloat) << "t " << t;
    }
  }
  EXPECT_EQ(wrong, static_cast<int>(std::lround(config.false_fix.recheck_s * 10)));
  // The offset is one cycle of the configured wavelength projected: it scales with it.
  config.false_fix.wavelength_m = 0.8619;
  const std::vector<GnssEpoch> wide = RunAfterOutage(config, 40.0);
  ASSERT_TRUE(wide[k].false_fix);
  EXPECT_LT(
      (wide[k].false_fix_offset_enu_m - (0.8619 / 0.1903) * l1[k].false_fix_offset_enu_m).norm(),
      1e-9);
}

TEST(GnssErrorsTest, WrongFixesNeedAMarginalGeometry) {
  GnssConfig config;
  config.false_fix.probability = 1.0;
  config.false_fix.marginal_sats = 0;
  config.false_fix.marginal_pdop = 100.0;  // nothing is marginal
  for (const GnssEpoch& e : RunAfterOutage(config, 40.0)) ASSERT_FALSE(e.false_fix);
  for (const GnssEpoch& e : RunAfterOutage(GnssConfig{}, 40.0)) ASSERT_FALSE(e.false_fix);
}

TEST(GnssErrorsTest, OptimisticReceiverScalesItsReportedSigmaOnly) {
  GnssConfig optimistic;
  optimistic.covariance_scale.fixed = 0.5;
  optimistic.covariance_scale.float_ = 0.25;
  const std::vector<GnssEpoch> honest = RunAfterOutage(GnssConfig{}, 40.0);
  const std::vector<GnssEpoch> claimed = RunAfterOutage(optimistic, 40.0);
  ASSERT_EQ(honest.size(), claimed.size());
  int fixed = 0, floating = 0;
  for (std::size_t i = 0; i < honest.size(); ++i) {
    ASSERT_EQ(honest[i].fix.status, claimed[i].fix.status);
    ASSERT_EQ(honest[i].error_enu_m, claimed[i].error_enu_m);
    const GnssStatus s = honest[i].fix.status;
    if (s == GnssStatus::kNone) continue;
    const double scale = s == GnssStatus::kFixed ? 0.5 : s == GnssStatus::kFloat ? 0.25 : 1.0;
    fixed += s == GnssStatus::kFixed;
    floating += s == GnssStatus::kFloat;
    EXPECT_NEAR(claimed[i].fix.position_cov_enu_m2(1, 1),
                scale * scale * honest[i].fix.position_cov_enu_m2(1, 1), 1e-15);
  }
  EXPECT_GT(fixed, 0);
  EXPECT_GT(floating, 0);
}

}  // namespace
}  // namespace sim
