// Tests the simulator with swaying trees (SimSetup::tree_tilt_rad): the run's own moving scene
// is re-posed per sweep and GNSS epoch, the stream stays byte-identical for a seed and any
// thread count, and the sway changes the scans of a calm run.
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <string>

#include "sim/simulator.h"
#include "worlds/generate.h"

namespace sim {
namespace {

worlds::World VolumetricWorld() {
  worlds::WorldConfig config;
  config.rows = 3;
  config.row_length_m = 10.0;
  config.headland_m = 4.0;
  config.foliage.volumetric = true;
  config.ground_cover.enabled = true;
  return worlds::GenerateWorld(config, worlds::RouteConfig{}, 3);
}

SimSetup SwaySetup(bool sway) {
  SimSetup setup;
  setup.duration_s = 1.0;
  setup.robot.standstill_s = 0.5;
  setup.lidar.preset = "vlp16";
  setup.seed = 42;
  if (sway) {
    setup.tree_tilt_rad = [](int tree, double t_s) {
      const double phase = 2.0 * 3.14159265358979 * 1.5 * t_s + 0.5 * tree;
      return Eigen::Vector2d(0.01 * std::cos(phase), 0.02 * std::sin(phase));
    };
  }
  return setup;
}

// The bytes of every scan point and GNSS fix, in order.
std::string Scans(const SimModel& model) {
  SimState state = MakeSimState(model);
  std::string out;
  while (auto m = Next(model, &state)) {
    if (const auto* pc = sim::Get<fusion::PointCloud>(*m)) {
      out.append(reinterpret_cast<const char*>(pc->points_lidar.data()),
                 pc->size() * sizeof(Eigen::Vector3f));
    } else if (const auto* fix = sim::Get<fusion::GnssFix>(*m)) {
      out.append(reinterpret_cast<const char*>(&fix->lat_deg), sizeof(double));
      out.append(reinterpret_cast<const char*>(&fix->num_sats), sizeof(fix->num_sats));
    }
  }
  return out;
}

TEST(SimulatorSwayTest, SwayingRunIsDeterministicAndDiffersFromCalm) {
  const SimModel swaying(VolumetricWorld(), SwaySetup(true));
  const SimModel calm(VolumetricWorld(), SwaySetup(false));
  const std::string a = Scans(swaying);
  std::string b;
  tbb::task_arena two(2);
  two.execute([&] { b = Scans(swaying); });
  EXPECT_GT(a.size(), 10000u);
  EXPECT_TRUE(a == b);
  EXPECT_FALSE(a == Scans(calm));
}

}  // namespace
}  // namespace sim
