// Tests the canopy-degraded GNSS model (sim/gnss.h): constellation, sky view through the
// canopy, receiver state machine (outages, re-fix times) and per-state error statistics.
#include "sim/gnss.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "test_meshes.h"

namespace sim {
namespace {

using fusion::GnssStatus;

using sim_test::AddQuad;
using sim_test::Ground;

// Horizontal leaf layer at height z covering the whole sky of an antenna near the origin.
worlds::Mesh Roof(float z) {
  worlds::Mesh m;
  AddQuad(&m, {-500, -500, z}, {500, -500, z}, {500, 500, z}, {-500, 500, z});
  return m;
}

// Closed box (all six faces).
void AddBox(worlds::Mesh* m, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  const float x0 = lo.x(), y0 = lo.y(), z0 = lo.z(), x1 = hi.x(), y1 = hi.y(), z1 = hi.z();
  AddQuad(m, {x0, y0, z0}, {x1, y0, z0}, {x1, y1, z0}, {x0, y1, z0});
  AddQuad(m, {x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1});
  AddQuad(m, {x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1});
  AddQuad(m, {x0, y1, z0}, {x1, y1, z0}, {x1, y1, z1}, {x0, y1, z1});
  AddQuad(m, {x0, y0, z0}, {x0, y1, z0}, {x0, y1, z1}, {x0, y0, z1});
  AddQuad(m, {x1, y0, z0}, {x1, y1, z0}, {x1, y1, z1}, {x1, y0, z1});
}

// Six dense hedge rows along x in [0, 50], 3.5 m apart, canopy 0.6 .. 3.0 m high, 1.2 m wide.
worlds::Mesh HedgeRows() {
  worlds::Mesh m;
  for (int row = -3; row < 3; ++row) {
    const float y = 1.75f + 3.5f * static_cast<float>(row);
    AddBox(&m, {0.0f, y - 0.6f, 0.6f}, {50.0f, y + 0.6f, 3.0f});
  }
  return m;
}

worlds::GeodeticOrigin Origin() { return worlds::GeodeticOrigin{34.25, 108.07, 450.0}; }

TEST(GnssConfigTest, DefaultValidatesAndRulesFire) {
  EXPECT_TRUE(Validate(GnssConfig{}, 100.0).empty());
  GnssConfig c;
  c.outages = {{10.0, 5.0}, {12.0, 1.0}};
  EXPECT_EQ(Validate(c, 100.0).size(), 1u);  // overlap
  EXPECT_EQ(Validate(c, 14.0).size(), 2u);   // and beyond the run
  c = GnssConfig{};
  c.float_min_clear_sats = 9;
  EXPECT_EQ(Validate(c, 100.0).size(), 1u);
  c = GnssConfig{};
  c.refix_held_s = 60.0;
  EXPECT_EQ(Validate(c, 100.0).size(), 1u);
}

TEST(GnssConstellationTest, TwentyToThirtySatellitesAboveTheMaskAndTheSkyMoves) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    Rng rng(seed);
    const GnssConstellation constellation(Origin(), &rng);
    const double mask = 10.0 * 3.14159265358979 / 180.0;
    for (double t : {0.0, 600.0, 1800.0}) {
      const auto sky = constellation.SkyAt(t, mask);
      EXPECT_GE(sky.size(), 18u) << "seed " << seed << " t " << t;
      EXPECT_LE(sky.size(), 32u) << "seed " << seed << " t " << t;
      for (const auto& s : sky) EXPECT_NEAR(s.los_enu.norm(), 1.0, 1e-9);
    }
    // MEO satellites move by about 0.5 deg per minute; geostationary ones stay put.
    const auto a = constellation.SkyAt(0.0, -1.6), b = constellation.SkyAt(60.0, -1.6);
    ASSERT_EQ(a.size(), b.size());
    double max_move = 0.0, geo_move = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const double move = std::acos(std::clamp(a[i].los_enu.dot(b[i].los_enu), -1.0, 1.0));
      if (constellation.satellites()[i].inclination_rad == 0.0) geo_move = std::max(geo_move, move);
      max_move = std::max(max_move, move);
    }
    EXPECT_GT(max_move, 0.2 * 3.14159265358979 / 180.0);
    EXPECT_LT(max_move, 2.0 * 3.14159265358979 / 180.0);
    EXPECT_LT(geo_move, 1e-6);
  }
}

TEST(GnssTest, OpenFieldIsFixedInMoreThan95PercentOfEpochs) {
  const EmbreeScene scene(Ground(), {}, {});
  Rng rng(21);
  const GnssModel model(GnssConfig{}, Origin(), &rng);
  GnssState state;
  int fixed = 0;
  const int epochs = 3000;
  for (int k = 0; k < epochs; ++k) {
    const GnssEpoch e =
        SimulateGnssEpoch(model, scene, k / 10.0, Eigen::Vector3d(k * 0.01, 0, 1), &state, &rng);
    if (e.fix.status == GnssStatus::kFixed) ++fixed;
    ASSERT_EQ(e.clear_sats, e.above_mask_sats);
  }
  EXPECT_GT(fixed, 0.95 * epochs);
}

TEST(GnssTest, DenseCanopyRowsLeaveFewerClearSatellitesThanTheHeadland) {
  const EmbreeScene scene(Ground(), {}, HedgeRows());
  Rng rng(22);
  const GnssModel model(GnssConfig{}, Origin(), &rng);
  GnssState row_state, headland_state;
  double row_clear = 0, headland_clear = 0, row_blocked = 0, headland_blocked = 0;
  const int epochs = 100;
  for (int k = 0; k < epochs; ++k) {
    const double t = k * 6.0;
    const GnssEpoch row =
        SimulateGnssEpoch(model, scene, t, Eigen::Vector3d(25, 0, 0.8), &row_state, &rng);
    const GnssEpoch head =
        SimulateGnssEpoch(model, scene, t, Eigen::Vector3d(58, 0, 0.8), &headland_state, &rng);
    row_clear += row.clear_sats;
    headland_clear += head.clear_sats;
    row_blocked += row.blocked_fraction;
    headland_blocked += head.blocked_fraction;
    ASSERT_LE(row.clear_sats, row.visible_sats);
  }
  EXPECT_LT(row_clear, 0.7 * headland_clear);
  EXPECT_GT(row_blocked / epochs, headland_blocked / epochs + 0.2);
}

TEST(GnssTest, ScheduledOutageGivesNoneExactlyOverItsInterval) {
  const EmbreeScene scene(Ground(), {}, {});
  GnssConfig config;
  config.outages = {{5.0, 3.0}};
  Rng rng(23);
  const GnssModel model(config, Origin(), &rng);
  GnssState state;
  for (int k = 0; k <= 500; ++k) {
    const double t = k / 10.0;
    const GnssEpoch e = SimulateGnssEpoch(model, scene, t, Eigen::Vector3d(0, 0, 1), &state, &rng);
    const bool in_outage = t >= 5.0 && t < 8.0;
    ASSERT_EQ(e.fix.status == GnssStatus::kNone, in_outage) << "t = " << t;
    if (in_outage) {
      EXPECT_TRUE(std::isnan(e.fix.lat_deg));
    }
    // A real loss: the ambiguities are resolved anew, refix_cold_s after the sky is back.
    if (t >= 8.0) {
      const bool fixed_expected = t >= 8.0 + config.refix_cold_s - 1e-9;
      ASSERT_EQ(e.fix.status == GnssStatus::kFixed, fixed_expected) << "t = " << t;
    }
  }
}

// Under a single leaf layer over the whole sky for `covered_s` from t = 10 s, then open again;
// returns the first time RTK fixed is back.
double RefixTime(double covered_s, double* jump_m) {
  const EmbreeScene open(Ground(), {}, {});
  const EmbreeScene covered(Ground(), {}, Roof(3.0f));
  Rng rng(24);
  const GnssModel model(GnssConfig{}, Origin(), &rng);
  GnssState state;
  Eigen::Vector3d last_fixed_error = Eigen::Vector3d::Zero();
  *jump_m = 0.0;
  for (int k = 0; k < 1500; ++k) {
    const double t = k / 10.0;
    const bool under = t >= 10.0 && t < 10.0 + covered_s;
    const GnssEpoch e =
        SimulateGnssEpoch(model, under ? covered : open, t, Eigen::Vector3d(0, 0, 1), &state, &rng);
    if (under) {
      EXPECT_EQ(e.clear_sats, 0);
      EXPECT_EQ(e.fix.status, GnssStatus::kSingle) << "t = " << t;
      if (std::abs(t - 10.0) < 1e-9) *jump_m = (e.error_enu_m - last_fixed_error).norm();
    }
    if (e.fix.status == GnssStatus::kFixed) {
      last_fixed_error = e.error_enu_m;
      if (t > 10.0) return t;
    }
  }
  return -1.0;
}

TEST(GnssTest, RefixIsQuickWhileAmbiguitiesAreHeldAndSlowAfterARealLoss) {
  const GnssConfig defaults;
  double jump_m = 0.0;
  // Covered 3 s (< ambiguity_hold_s): fixed again refix_held_s after the sky is back.
  EXPECT_NEAR(RefixTime(3.0, &jump_m), 13.0 + defaults.refix_held_s, 0.15);
  // Falling from fixed to single jumps by decimetres to metres.
  EXPECT_GT(jump_m, 0.1);
  // Covered 15 s (> ambiguity_hold_s): refix_cold_s.
  EXPECT_NEAR(RefixTime(15.0, &jump_m), 25.0 + defaults.refix_cold_s, 0.15);
}

struct StateCase {
  GnssStatus state;
  int fixed_min_clear_sats;
  int float_min_clear_sats;
};

// The parameter as gtest prints it in the test's name (else the struct's bytes, padding included).
void PrintTo(const StateCase& c, std::ostream* os) {
  *os << static_cast<int>(c.state) << "/" << c.fixed_min_clear_sats << "/"
      << c.float_min_clear_sats;
}

class GnssErrorStatisticsTest : public ::testing::TestWithParam<StateCase> {};

TEST_P(GnssErrorStatisticsTest, ErrorsMatchTheConfiguredSigmaOfTheState) {
  const StateCase sc = GetParam();
  const EmbreeScene scene(Ground(), {}, {});
  GnssConfig config;
  config.rate_hz = 1.0;
  // Thresholds out of reach keep the receiver in the state under test; short correlation times
  // give many independent samples.
  config.fixed_min_clear_sats = sc.fixed_min_clear_sats;
  config.float_min_clear_sats = sc.float_min_clear_sats;
  config.fixed.tau_s = config.float_.tau_s = config.single.tau_s = 0.2;
  Rng rng(25);
  const GnssModel model(config, Origin(), &rng);
  const GnssStateNoise noise = model.NoiseOf(sc.state);
  GnssState state;
  double sum_h2 = 0, sum_v2 = 0;
  int n = 0;
  for (int k = 0; k < 4000; ++k) {
    const GnssEpoch e = SimulateGnssEpoch(model, scene, k, Eigen::Vector3d(0, 0, 1), &state, &rng);
    ASSERT_EQ(e.fix.status, sc.state) << "epoch " << k;
    sum_h2 += e.error_enu_m.x() * e.error_enu_m.x() + e.error_enu_m.y() * e.error_enu_m.y();
    sum_v2 += e.error_enu_m.z() * e.error_enu_m.z();
    ++n;
    ASSERT_NEAR(e.fix.position_cov_enu_m2(0, 0), noise.sigma_h_m * noise.sigma_h_m, 1e-12);
    ASSERT_NEAR(e.fix.position_cov_enu_m2(2, 2), noise.sigma_v_m * noise.sigma_v_m, 1e-12);
  }
  EXPECT_NEAR(std::sqrt(sum_h2 / (2 * n)) / noise.sigma_h_m, 1.0, 0.1);
  EXPECT_NEAR(std::sqrt(sum_v2 / n) / noise.sigma_v_m, 1.0, 0.1);
}

INSTANTIATE_TEST_SUITE_P(States,
                         GnssErrorStatisticsTest,
                         ::testing::Values(StateCase{GnssStatus::kFixed, 7, 5},
                                           StateCase{GnssStatus::kFloat, 40, 5},
                                           StateCase{GnssStatus::kSingle, 40, 40}));

TEST(GnssTest, ErrorsAreTimeCorrelatedAndReportedInGeodeticCoordinates) {
  const EmbreeScene scene(Ground(), {}, {});
  Rng rng(26);
  const GnssModel model(GnssConfig{}, Origin(), &rng);
  GnssState state;
  std::vector<double> east;
  const Eigen::Vector3d antenna(30.0, -20.0, 1.0);
  for (int k = 0; k < 3000; ++k) {
    const GnssEpoch e = SimulateGnssEpoch(model, scene, k / 10.0, antenna, &state, &rng);
    ASSERT_EQ(e.fix.status, GnssStatus::kFixed);
    east.push_back(e.error_enu_m.x());
    if (k == 0) {
      // 30 m east, 20 m south of the origin.
      const double m_per_deg_lat = 110900.0;
      EXPECT_NEAR((e.fix.lat_deg - 34.25) * m_per_deg_lat, -20.0 + e.error_enu_m.y(), 0.5);
      EXPECT_GT(e.fix.lon_deg, 108.07);
      EXPECT_NEAR(e.fix.alt_m, 450.0 + 1.0 + e.error_enu_m.z(), 0.01);
    }
  }
  // Lag-one autocorrelation exp(-0.1 s / tau): 0.98 for tau = 5 s (white noise would give 0).
  double c0 = 0, c1 = 0;
  for (std::size_t i = 0; i + 1 < east.size(); ++i) {
    c0 += east[i] * east[i];
    c1 += east[i] * east[i + 1];
  }
  EXPECT_GT(c1 / c0, 0.9);
}

}  // namespace
}  // namespace sim
