// Wind sway: calm gives no motion, a steady wind the static drag deflection, gusts travel with the
// mean wind, and a released tree rings at its first-mode frequency with its damping.
#include "sim/wind.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/units.h"

using glio::units::kPi;

namespace sim {
namespace {

std::vector<worlds::Tree> RowOfTrees(int n, double spacing_m) {
  std::vector<worlds::Tree> trees;
  for (int i = 0; i < n; ++i) {
    worlds::Tree t;
    t.base_m = Eigen::Vector3d(i * spacing_m, 0.0, 0.0);
    t.canopy_xy_m = t.base_m.head<2>();
    trees.push_back(t);
  }
  return trees;
}

TEST(Wind, CalmMovesNothing) {
  const WindModel model(WindConfig{}, RowOfTrees(3, 1.2), 10.0, 1);
  EXPECT_TRUE(model.calm());
  WindState state = MakeWindState(model);
  AdvanceWind(model, 2.0, &state);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(TreeTiltRad(model, state, i, 1.9).x(), 0.0);
    EXPECT_EQ(TreeTiltRad(model, state, i, 1.9).y(), 0.0);
  }
}

TEST(Wind, SteadyWindGivesTheStaticDragDeflection) {
  WindConfig config;
  config.speed_mps = 5.0;
  config.direction_deg = 90.0;  // towards +y, across the row
  const WindModel model(config, RowOfTrees(2, 1.2), 10.0, 1);
  const TreeSway& tree = model.trees()[0];
  const double force_n = 0.5 * 1.225 * config.drag_coefficient * tree.frontal_area_m2 * 25.0;
  const double x_m = force_n / tree.stiffness_npm;
  WindState state = MakeWindState(model);
  AdvanceWind(model, 3.0, &state);
  const Eigen::Vector2d tilt = TreeTiltRad(model, state, 0, 3.0);
  // A push towards +y turns the tree about -x by x / h.
  EXPECT_NEAR(tilt.x(), -x_m / tree.crown_height_m, 1e-3 * x_m / tree.crown_height_m);
  EXPECT_NEAR(tilt.y(), 0.0, 1e-12);
  EXPECT_GT(x_m, 0.0);
}

TEST(Wind, GustsTravelWithTheMeanWind) {
  WindConfig config;
  config.speed_mps = 3.0;
  config.gust_mps = 1.0;
  config.direction_deg = 0.0;  // along the row (+x)
  const WindModel model(config, RowOfTrees(40, 1.2), 20.0, 7);
  const Eigen::Vector2d p(5.0, 0.0);
  for (double t : {1.0, 4.3, 9.9}) {
    const Eigen::Vector2d here = model.WindAt(p, t);
    const Eigen::Vector2d later = model.WindAt(p + Eigen::Vector2d(6.0, 0.0), t + 2.0);
    EXPECT_NEAR((here - later).norm(), 0.0, 1e-5);
  }
  // The gusts vary: two points 10 correlation lengths apart differ.
  EXPECT_GT((model.WindAt(p, 1.0) - model.WindAt(p, 11.0)).norm(), 1e-3);
}

TEST(Wind, ReleasedTreeRingsAtItsFirstModeWithItsDamping) {
  WindConfig config;
  config.speed_mps = 3.0;       // steady: the tree rests at its static deflection
  config.damping_ratio = 0.05;  // lightly damped: many cycles to count
  const WindModel model(config, RowOfTrees(1, 1.2), 20.0, 3);
  const TreeSway& tree = model.trees()[0];
  WindState state = MakeWindState(model);
  const double rest = TreeTiltRad(model, state, 0, 0.0).x();
  state.x_m[0].y() += 0.01;  // pull the crown 1 cm across the row and let go
  std::vector<double> t_s, dev;
  for (double t = 0.002; t < 3.0; t += 0.002) {
    AdvanceWind(model, t, &state);
    t_s.push_back(t);
    dev.push_back(TreeTiltRad(model, state, 0, t).x() - rest);
  }
  // Period from the upward zero crossings, damping from the logarithmic decrement of the peaks.
  std::vector<double> up, peaks;
  for (std::size_t i = 1; i + 1 < dev.size(); ++i) {
    if (dev[i - 1] < 0.0 && dev[i] >= 0.0) up.push_back(t_s[i]);
    if (std::abs(dev[i]) > std::abs(dev[i - 1]) && std::abs(dev[i]) >= std::abs(dev[i + 1]) &&
        dev[i] * dev[i - 1] > 0.0) {
      peaks.push_back(std::abs(dev[i]));
    }
  }
  ASSERT_GE(up.size(), 5u);
  const double f_hz = static_cast<double>(up.size() - 1) / (up.back() - up.front());
  const double fd_hz = tree.omega_radps / (2.0 * kPi) * std::sqrt(1.0 - 0.05 * 0.05);
  EXPECT_NEAR(f_hz, fd_hz, 0.02 * fd_hz);
  ASSERT_GE(peaks.size(), 6u);
  // Half-cycle decrement: ln(a_k / a_{k+1}) = pi zeta / sqrt(1 - zeta^2).
  const double zeta = std::log(peaks[0] / peaks[4]) / 4.0 / kPi;
  EXPECT_NEAR(zeta, 0.05, 0.01);
}

TEST(Wind, SameSeedSameSwayOtherSeedOther) {
  WindConfig config;
  config.speed_mps = 3.0;
  config.gust_mps = 1.0;
  auto run = [&](std::uint64_t seed) {
    const WindModel model(config, RowOfTrees(5, 1.2), 5.0, seed);
    WindState state = MakeWindState(model);
    AdvanceWind(model, 2.0, &state);
    return TreeTiltRad(model, state, 3, 1.77);
  };
  EXPECT_EQ(run(1), run(1));
  EXPECT_NE(run(1), run(2));
}

}  // namespace
}  // namespace sim
