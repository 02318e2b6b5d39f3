// Tests the Simulator (sim/simulator): messages come in time order at the configured rates, a
// sweep is published at its end with its points inside it, truth and GNSS truth agree, and the
// same scenario and seed give a byte-identical message stream, also with 2 TBB threads.
#include "sim/simulator.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "worlds/generate.h"

namespace sim {
namespace {

worlds::World SmallWorld() {
  worlds::WorldConfig config;
  config.rows = 3;
  config.row_length_m = 10.0;
  config.headland_m = 4.0;
  return worlds::GenerateWorld(config, worlds::RouteConfig{}, 3);
}

SimSetup SmallSetup(double duration_s) {
  SimSetup setup;
  setup.duration_s = duration_s;
  setup.robot.standstill_s = 0.5;
  setup.lidar.preset = "vlp16";
  setup.seed = 42;
  return setup;
}

template <class T>
void Append(std::string* out, const T& v) {
  out->append(reinterpret_cast<const char*>(&v), sizeof(T));
}

// Every byte of every message, in order.
std::string Serialize(const SimModel& model) {
  SimState state = MakeSimState(model);
  std::string out;
  while (auto m = Next(model, &state)) {
    Append(&out, m->t_s);
    Append(&out, m->data.index());
    if (const auto* imu = sim::Get<fusion::ImuSample>(*m)) {
      Append(&out, imu->accel_mps2);
      Append(&out, imu->gyro_radps);
    } else if (const auto* pc = sim::Get<fusion::PointCloud>(*m)) {
      Append(&out, pc->t_start_s);
      for (std::size_t i = 0; i < pc->size(); ++i) {
        Append(&out, pc->points_lidar[i]);
        Append(&out, pc->time_offset_s[i]);
        Append(&out, pc->ring[i]);
      }
    } else if (const auto* fix = sim::Get<fusion::GnssFix>(*m)) {
      Append(&out, fix->lat_deg);
      Append(&out, fix->lon_deg);
      Append(&out, fix->alt_m);
      Append(&out, fix->status);
    } else if (const auto* truth = sim::Get<TruthSample>(*m)) {
      Append(&out, truth->T_world_body.matrix());
    }
  }
  return out;
}

TEST(SimulatorTest, MessagesInTimeOrderAtTheirRates) {
  const SimModel model(SmallWorld(), SmallSetup(2.0));
  SimState state = MakeSimState(model);
  double last_t = -1.0;
  int imu = 0, truth = 0, fixes = 0, gnss_truth = 0, scans = 0;
  Eigen::Vector3d last_antenna = Eigen::Vector3d::Zero();
  while (auto m = Next(model, &state)) {
    ASSERT_GE(m->t_s, last_t) << "message " << imu + truth + fixes + gnss_truth + scans;
    last_t = m->t_s;
    if (const auto* s = sim::Get<fusion::ImuSample>(*m)) {
      EXPECT_EQ(s->t_s, m->t_s);
      ++imu;
    } else if (const auto* t = sim::Get<TruthSample>(*m)) {
      last_antenna = t->antenna_world_m;
      ++truth;
    } else if (const auto* f = sim::Get<fusion::GnssFix>(*m)) {
      EXPECT_EQ(f->t_s, m->t_s);
      ++fixes;
    } else if (const auto* g = sim::Get<GnssTruth>(*m)) {
      // The epoch's truth antenna is the truth record's at the same time (both at 10 Hz ticks).
      EXPECT_LT((g->antenna_world_m - last_antenna).norm(), 0.03);
      ++gnss_truth;
    } else if (const auto* pc = sim::Get<fusion::PointCloud>(*m)) {
      // Published at the sweep end; every point fired inside the sweep.
      EXPECT_NEAR(pc->t_start_s, m->t_s - 0.1, 1e-9);
      ASSERT_FALSE(pc->empty());
      for (float dt : pc->time_offset_s) ASSERT_LE(dt, 0.1f + 1e-6f);
      ++scans;
    }
  }
  EXPECT_EQ(imu, 401);    // 0 .. 2 s at 200 Hz
  EXPECT_EQ(truth, 201);  // 100 Hz
  EXPECT_EQ(fixes, 21);   // 10 Hz
  EXPECT_EQ(gnss_truth, fixes);
  EXPECT_EQ(scans, 20);  // sweeps ending at 0.1 .. 2.0 s
}

TEST(SimulatorTest, ImuAtStandstillReadsGravityAndRobotMovesAfterIt) {
  SimSetup setup = SmallSetup(2.5);
  setup.lidar_enabled = false;
  setup.gnss_enabled = false;
  setup.robot.standstill_s = 1.0;
  const SimModel model(SmallWorld(), setup);
  SimState state = MakeSimState(model);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  Eigen::Vector3d start = Eigen::Vector3d::Zero(), end = Eigen::Vector3d::Zero();
  while (auto m = Next(model, &state)) {
    if (const auto* s = sim::Get<fusion::ImuSample>(*m)) {
      if (s->t_s > 0.3 && s->t_s < 1.0) {
        sum += s->accel_mps2;
        ++n;
      }
    } else if (const auto* t = sim::Get<TruthSample>(*m)) {
      if (t->t_s == 0.5) start = t->T_world_body.translation();
      end = t->T_world_body.translation();
    }
  }
  const Eigen::Vector3d mean = sum / n;
  EXPECT_NEAR(mean.z(), -9.81, 0.1);  // IMU z points down (Table 1 mounting)
  EXPECT_LT(mean.head<2>().norm(), 0.3);
  EXPECT_GT((end - start).norm(), 0.2);  // driving after the standstill
}

TEST(SimulatorTest, ImuSpecificForceIntegratesToTheTruthsVelocityChange) {
  // A noiseless, bias-free IMU on the driving robot: over each second its specific force, turned
  // into the world by the truth's attitude and less gravity, sums to the velocity change of the
  // IMU's own point (body origin velocity + omega x lever) as the physics integrated it. An IMU
  // that point-sampled the physics at its output rate aliased the contact vibration into this
  // sum (sim/simulator.cc, MeanOverInterval).
  SimSetup setup = SmallSetup(6.0);
  setup.lidar_enabled = false;
  setup.gnss_enabled = false;
  setup.imu.gyro_noise_density_dps_rthz = 0.0;
  setup.imu.gyro_bias_instability_dph = 0.0;
  setup.imu.gyro_turn_on_bias_dps = 0.0;
  setup.imu.accel_noise_density_ug_rthz = 0.0;
  setup.imu.accel_bias_instability_ug = 0.0;
  setup.imu.accel_turn_on_bias_mg = 0.0;
  const SimModel model(SmallWorld(), setup);
  SimState state = MakeSimState(model);
  std::vector<TruthSample> truth;
  std::vector<fusion::ImuSample> imu;
  while (auto m = Next(model, &state)) {
    if (const auto* t = sim::Get<TruthSample>(*m)) truth.push_back(*t);
    if (const auto* s = sim::Get<fusion::ImuSample>(*m)) imu.push_back(*s);
  }
  const Eigen::Isometry3d& T_body_imu = setup.extrinsics.T_body_imu;
  const auto truth_at = [&](double t) {  // the 100 Hz sample nearest to t
    const auto i = static_cast<std::size_t>(std::lround(t * 100.0));
    return truth.at(std::min(i, truth.size() - 1));
  };
  const auto imu_velocity = [&](double t) {
    const TruthSample& s = truth_at(t);
    return Eigen::Vector3d(s.v_world_body_mps +
                           s.T_world_body.linear() *
                               s.omega_body_radps.cross(T_body_imu.translation()));
  };
  const Eigen::Vector3d g(0.0, 0.0, -model.physics().model->opt.gravity[2]);
  double worst = 0.0;
  for (double t0 = 2.0; t0 < 5.5; t0 += 1.0) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t k = 1; k < imu.size(); ++k) {
      const double t = imu[k].t_s, dt = t - imu[k - 1].t_s;
      if (t <= t0 || t > t0 + 1.0) continue;
      const Eigen::Matrix3d R = truth_at(t - 0.5 * dt).T_world_body.linear() * T_body_imu.linear();
      sum += dt * (R * imu[k].accel_mps2 - g);
    }
    const Eigen::Vector3d dv = imu_velocity(t0 + 1.0) - imu_velocity(t0);
    worst = std::max(worst, (sum - dv).head<2>().norm());
  }
  // Point sampling: 5.0 mm/s; the interval means: 0.1 mm/s (the truth's 100 Hz attitude).
  EXPECT_LT(worst, 0.001) << "m/s over 1 s, horizontal";
}

TEST(SimulatorTest, SameSeedGivesIdenticalStreamAlsoWithTwoThreads) {
  const SimModel model(SmallWorld(), SmallSetup(1.0));
  const std::string a = Serialize(model);
  std::string b, c;
  tbb::task_arena one(1);
  one.execute([&] { b = Serialize(model); });
  tbb::task_arena two(2);
  two.execute([&] { c = Serialize(model); });
  EXPECT_GT(a.size(), 100000u);
  EXPECT_TRUE(a == b);
  EXPECT_TRUE(a == c);
  // A different seed changes the noise.
  SimSetup other = SmallSetup(1.0);
  other.seed = 43;
  const SimModel model2(SmallWorld(), other);
  EXPECT_FALSE(a == Serialize(model2));
}

}  // namespace
}  // namespace sim
