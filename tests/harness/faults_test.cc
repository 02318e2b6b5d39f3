// Tests harness/faults (the injector on the message stream) and harness/fault_scores (injected
// versus detected, error and recovery): each kind acts only inside its window and only on its
// sensor, nothing is lost that a fault did not drop, the probabilistic kinds are deterministic
// per seed, and the tally attributes the core's counts to the right fault.
#include "harness/faults.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "harness/fault_scores.h"

namespace harness {
namespace {

// 4 s of messages: IMU at 200 Hz, GNSS at 10 Hz (+ its truth), scans at 10 Hz of 360 points
// all around, in publish order.
std::vector<sim::Message> Stream() {
  std::vector<sim::Message> out;
  for (int i = 1; i <= 800; ++i) {
    const double t = i * 0.005;
    fusion::ImuSample s;
    s.t_s = t;
    s.accel_mps2 = {0.3, 0.0, 9.81};
    s.gyro_radps = {0.0, 0.0, 0.1};
    out.push_back({t, feed::SensorMessage(s)});
    if (i % 20 == 0) {
      fusion::GnssFix f;
      f.t_s = t;
      f.lat_deg = 34.25;
      f.lon_deg = 108.07;
      f.status = fusion::GnssStatus::kFloat;
      f.num_sats = 12;
      out.push_back({t, feed::SensorMessage(f)});
      sim::GnssTruth g;
      g.t_s = t;
      g.state = f.status;
      out.push_back({t, g});
      fusion::PointCloud c;
      c.t_start_s = t - 0.1;
      for (int k = 0; k < 360; ++k) {
        const double a = k * 3.14159265358979323846 / 180.0;
        c.points_lidar.emplace_back(static_cast<float>(5 * std::cos(a)),
                                    static_cast<float>(5 * std::sin(a)), 0.0f);
        c.time_offset_s.push_back(static_cast<float>(k / 3600.0));
        c.ring.push_back(0);
        c.intensity.push_back(1.0f);
      }
      out.push_back({t, feed::SensorMessage(std::move(c))});
    }
  }
  return out;
}

std::vector<sim::Message> Inject(const std::vector<FaultConfig>& faults,
                                 std::uint64_t seed = 1,
                                 FaultInjector* keep = nullptr) {
  FaultInjector injector(faults, seed);
  std::vector<sim::Message> out;
  for (const sim::Message& m : Stream()) injector.Push(m, &out);
  injector.Flush(&out);
  if (keep != nullptr) *keep = injector;
  return out;
}

template <class T>
std::vector<const T*> All(const std::vector<sim::Message>& messages) {
  std::vector<const T*> out;
  for (const sim::Message& m : messages) {
    if (const T* p = sim::Get<T>(m)) out.push_back(p);
  }
  return out;
}

FaultConfig Fault(FaultKind kind, double start_s, double duration_s) {
  FaultConfig f;
  f.kind = kind;
  f.start_s = start_s;
  f.duration_s = duration_s;
  return f;
}

TEST(Faults, NoFaultsPassEverythingUnchanged) {
  const std::vector<sim::Message> in = Stream();
  const std::vector<sim::Message> out = Inject({});
  ASSERT_EQ(out.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    ASSERT_EQ(out[i].t_s, in[i].t_s) << i;
    ASSERT_EQ(out[i].data.index(), in[i].data.index()) << i;
  }
}

TEST(Faults, GnssJumpOffsetsOnlyTheFixesInsideItsWindow) {
  FaultConfig f = Fault(FaultKind::kGnssJump, 1.0, 1.0);
  f.offset_m = 10.0;
  f.azimuth_deg = 0.0;  // north
  FaultInjector injector({}, 1);
  const std::vector<sim::Message> out = Inject({f}, 1, &injector);
  int offset = 0;
  for (const fusion::GnssFix* fix : All<fusion::GnssFix>(out)) {
    const double north_m = (fix->lat_deg - 34.25) * 3.14159265358979323846 / 180.0 * 6378137.0;
    const bool inside = fix->t_s >= 1.0 && fix->t_s < 2.0;
    EXPECT_NEAR(north_m, inside ? 10.0 : 0.0, 1e-6) << fix->t_s;
    EXPECT_NEAR(fix->lon_deg, 108.07, 1e-12);
    EXPECT_EQ(fix->status, fusion::GnssStatus::kFloat);
    offset += inside ? 1 : 0;
  }
  EXPECT_EQ(offset, 10);
  EXPECT_EQ(injector.Injected().at(0).messages, 10);
  // The GNSS truth of an offset fix carries the offset in its reported error.
  for (const sim::GnssTruth* g : All<sim::GnssTruth>(out)) {
    EXPECT_NEAR(g->error_enu_m.y(), g->t_s >= 1.0 && g->t_s < 2.0 ? 10.0 : 0.0, 1e-9) << g->t_s;
  }
}

TEST(Faults, FalseFixClaimsRtkFixed) {
  const std::vector<sim::Message> out = Inject({Fault(FaultKind::kGnssFalseFix, 1.0, 0.5)});
  int fixed = 0;
  for (const fusion::GnssFix* fix : All<fusion::GnssFix>(out)) {
    if (fix->status == fusion::GnssStatus::kFixed) {
      ++fixed;
      EXPECT_GE(fix->t_s, 1.0);
      EXPECT_LT(fix->t_s, 1.5);
      EXPECT_LT(fix->position_cov_enu_m2(0, 0), 0.001);
    }
  }
  EXPECT_EQ(fixed, 5);
}

TEST(Faults, GapsAndBlackoutsDropExactlyTheirWindow) {
  const std::vector<sim::Message> out =
      Inject({Fault(FaultKind::kImuGap, 1.0, 0.5), Fault(FaultKind::kLidarBlackout, 2.0, 1.0)});
  EXPECT_EQ(All<fusion::ImuSample>(out).size(), 800u - 100u);
  for (const fusion::ImuSample* s : All<fusion::ImuSample>(out)) {
    EXPECT_FALSE(s->t_s >= 1.0 && s->t_s < 1.5) << s->t_s;
  }
  EXPECT_EQ(All<fusion::PointCloud>(out).size(), 40u - 10u);
  EXPECT_EQ(All<fusion::GnssFix>(out).size(), 40u);
}

TEST(Faults, SpikeSaturationAndClockJumpActOnTheirSensorOnly) {
  FaultConfig spike = Fault(FaultKind::kImuSpike, 0.5, 0.1);
  FaultConfig sat = Fault(FaultKind::kImuSaturation, 1.0, 1.0);
  sat.saturation_gyro_radps = 0.05;
  FaultConfig jump = Fault(FaultKind::kClockJump, 3.0, 0.5);
  jump.sensor = FaultSensor::kLidar;
  jump.jump_s = -0.35;
  const std::vector<sim::Message> out = Inject({spike, sat, jump});
  for (const fusion::ImuSample* s : All<fusion::ImuSample>(out)) {
    const bool spiked = s->t_s >= 0.5 && s->t_s < 0.6;
    EXPECT_NEAR(s->accel_mps2.x(), spiked ? 50.3 : 0.3, 1e-9) << s->t_s;
    const bool clipped = s->t_s >= 1.0 && s->t_s < 2.0;
    EXPECT_NEAR(s->gyro_radps.z(), clipped ? 0.05 : 0.1, 1e-12) << s->t_s;
  }
  int jumped = 0;
  double last = -1.0;
  for (const fusion::PointCloud* c : All<fusion::PointCloud>(out)) {
    if (c->t_start_s <= last) ++jumped;  // a stamp that went back
    last = c->t_start_s;
  }
  EXPECT_EQ(jumped, 1);
}

TEST(Faults, PartialBlocksOnlyTheSector) {
  FaultConfig f = Fault(FaultKind::kLidarPartial, 0.0, 5.0);  // every scan, t <= 4 s
  f.sector_start_deg = -45.0;
  f.sector_width_deg = 90.0;
  const std::vector<sim::Message> out = Inject({f});
  for (const fusion::PointCloud* c : All<fusion::PointCloud>(out)) {
    ASSERT_EQ(c->size(), 270u);
    ASSERT_EQ(c->time_offset_s.size(), c->size());
    ASSERT_EQ(c->ring.size(), c->size());
    for (const Eigen::Vector3f& p : c->points_lidar) {
      const double az = std::atan2(p.y(), p.x()) * 180.0 / 3.14159265358979323846;
      ASSERT_FALSE(az >= -45.0 + 1e-6 && az < 45.0 - 1e-6) << az;
    }
  }
}

TEST(Faults, MessageFaultsConserveOrDropAndAreDeterministicPerSeed) {
  FaultConfig drop = Fault(FaultKind::kMessageDrop, 0.0, 4.0);
  drop.probability = 0.3;
  const std::vector<sim::Message> a = Inject({drop}, 7);
  const std::vector<sim::Message> b = Inject({drop}, 7);
  const std::vector<sim::Message> c = Inject({drop}, 8);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i].t_s, b[i].t_s) << i;
  const std::size_t kept = All<fusion::ImuSample>(a).size();
  EXPECT_GT(kept, 800u * 6 / 10);
  EXPECT_LT(kept, 800u * 8 / 10);
  EXPECT_NE(kept, All<fusion::ImuSample>(c).size());

  FaultConfig dup = Fault(FaultKind::kMessageDuplicate, 1.0, 1.0);
  dup.sensor = FaultSensor::kGnss;
  EXPECT_EQ(All<fusion::GnssFix>(Inject({dup})).size(), 40u + 10u);

  FaultConfig reorder = Fault(FaultKind::kMessageReorder, 1.0, 0.05);
  const std::vector<sim::Message> r = Inject({reorder});
  const std::vector<const fusion::ImuSample*> imu = All<fusion::ImuSample>(r);
  ASSERT_EQ(imu.size(), 800u);  // nothing lost
  int back = 0;
  for (std::size_t i = 1; i < imu.size(); ++i) back += imu[i]->t_s < imu[i - 1]->t_s ? 1 : 0;
  EXPECT_GE(back, 1);
}

TEST(Faults, ValidateNamesTheFaultAndKey) {
  FaultConfig late = Fault(FaultKind::kImuGap, 29.0, 2.0);
  FaultConfig zero = Fault(FaultKind::kClockJump, 1.0, 1.0);
  zero.jump_s = 0.0;
  const std::vector<std::string> errors = Validate({late, zero}, 30.0);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[0].rfind("faults.0.start_s + duration_s", 0), 0u) << errors[0];
  EXPECT_EQ(errors[1].rfind("faults.1.jump_s", 0), 0u) << errors[1];
}

TEST(FaultScores, TallyCountsTheCoreInsideTheWindowOnly) {
  const FaultConfig gap = Fault(FaultKind::kImuGap, 2.0, 0.5);
  FaultTally tally({gap}, fusion::Mode::kLio);
  feed::CoreCounters before, after;
  after.faults.imu_gaps = 1;
  tally.Observe(1.0, before, after);  // before the window: not this fault's
  tally.Observe(2.6, before, after);  // first sample after the gap, within the grace
  tally.Observe(9.0, before, after);  // long after
  EXPECT_EQ(tally.detected().at(0), 1);
  FaultTally lo({gap}, fusion::Mode::kLo);  // lo never reads the IMU
  lo.Observe(2.6, before, after);
  EXPECT_EQ(lo.detected().at(0), 0);
}

TEST(FaultScores, AFalseFixIsDetectedByTheGnssFiltersGates) {
  // A false fix a few decimetres off passes the 5 m health check: the filter's innovation and
  // displacement rejections are its detections.
  FaultConfig ff = Fault(FaultKind::kGnssFalseFix, 2.0, 1.0);
  EXPECT_EQ(DetectorOf(ff), "gnss_jumps+gnss_rejected_innovation+gnss_rejected_displacement");
  FaultTally tally({ff}, fusion::Mode::kGlio);
  feed::CoreCounters before, after;
  after.gnss.rejected_innovation = 3;
  after.gnss.rejected_displacement = 1;
  after.gnss.accepted = 5;  // not a detection
  tally.Observe(2.5, before, after);
  EXPECT_EQ(tally.detected().at(0), 4);
  FaultTally lio({ff}, fusion::Mode::kLio);  // lio never reads GNSS
  lio.Observe(2.5, before, after);
  EXPECT_EQ(lio.detected().at(0), 0);

  // detected_min fails the run below it, for the modes that read the sensor only.
  ff.detected_min = 5;
  const std::vector<InjectedFault> injected = {{ff, 10}};
  const std::vector<reports::ErrorRow> no_rows;
  std::vector<std::string> failed;
  nlohmann::ordered_json json;
  AddInjectionReport(injected, tally.detected(), no_rows, "glio", fusion::Mode::kGlio, &json,
                     &failed);
  ASSERT_EQ(failed.size(), 1u);
  EXPECT_EQ(failed[0], "glio: faults.0 (gnss_false_fix) detected = 4 is below 5");
  EXPECT_FALSE(json["injected"][0]["detected_min"]["passed"].get<bool>());
  failed.clear();
  AddInjectionReport(injected, lio.detected(), no_rows, "lio", fusion::Mode::kLio, &json, &failed);
  EXPECT_TRUE(failed.empty());
  ff.detected_min = 4;
  AddInjectionReport({{ff, 10}}, tally.detected(), no_rows, "glio", fusion::Mode::kGlio, &json,
                     &failed);
  EXPECT_TRUE(failed.empty());
}

TEST(FaultScores, ErrorBoundAndRecoveryTime) {
  const FaultConfig f = Fault(FaultKind::kGnssJump, 10.0, 2.0);
  std::vector<reports::ErrorRow> rows;
  for (int i = 0; i < 300; ++i) {
    reports::ErrorRow r;
    r.mode = "glio";
    r.t_s = i * 0.1;
    r.trans_err_m = 0.05;
    if (r.t_s >= 10.0 && r.t_s < 13.0) r.trans_err_m = 0.8;  // back 1 s after the end
    rows.push_back(r);
  }
  const FaultScore s = ScoreFault(f, rows, "glio");
  EXPECT_DOUBLE_EQ(s.baseline_error_m, 0.05);
  EXPECT_DOUBLE_EQ(s.max_error_m, 0.8);
  ASSERT_TRUE(s.recovery_s.has_value());
  EXPECT_NEAR(*s.recovery_s, 1.0, 0.11);
  EXPECT_FALSE(ScoreFault(f, rows, "lio").recovery_s.has_value());  // no rows of that mode
}

}  // namespace
}  // namespace harness
