// Tests fusion/gnss: Gauss-Krueger round trip, status check, Eq. (5) health check, the rho
// registration check and the T_W_G yaw estimated from tracks.
#include "fusion/gnss.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "worlds/rng.h"

namespace fusion {
namespace {

TEST(Gnss, GaussKruegerRoundTripBelowOneMillimetreOver10Km) {
  const GaussKruger gk(34.25, 108.07, 450.0);
  worlds::Rng rng(3);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d p(rng.Uniform(-10000, 10000), rng.Uniform(-10000, 10000),
                            rng.Uniform(-50, 50));
    double lat = 0, lon = 0, alt = 0;
    gk.Reverse(p, &lat, &lon, &alt);
    const Eigen::Vector3d q = gk.Forward(lat, lon, alt);
    ASSERT_LT((p - q).norm(), 1e-3) << "sample " << i;
  }
  // The origin maps to zero; 0.001 deg of latitude is about 111 m north.
  EXPECT_LT(gk.Forward(34.25, 108.07, 450.0).norm(), 1e-9);
  const Eigen::Vector3d n = gk.Forward(34.251, 108.07, 450.0);
  EXPECT_NEAR(n.y(), 110.9, 0.3);
  EXPECT_NEAR(n.x(), 0.0, 1e-6);
}

TEST(Gnss, FewerThanFourSatellitesAreDiscarded) {
  GnssFix f;
  f.status = GnssStatus::kFixed;
  f.num_sats = 3;
  EXPECT_EQ(CheckGnssStatus(f, 4), GnssReject::kFewSatellites);
  f.num_sats = 4;
  EXPECT_EQ(CheckGnssStatus(f, 4), GnssReject::kNone);
  f.status = GnssStatus::kNone;
  EXPECT_EQ(CheckGnssStatus(f, 4), GnssReject::kNoFix);
}

TEST(Gnss, HealthCheckRejectsSixMetreJumpAcceptsOneMetre) {
  const Eigen::Vector3d pred(10.0, 2.0, 0.5);
  double d2 = 0.0;
  EXPECT_TRUE(GnssHealthy(pred + Eigen::Vector3d(0.6, 0.8, 0.0), pred, 5.0, &d2));
  EXPECT_NEAR(d2, 1.0, 1e-12);
  EXPECT_FALSE(GnssHealthy(pred + Eigen::Vector3d(0.0, 6.0, 0.0), pred, 5.0, &d2));
  EXPECT_NEAR(d2, 36.0, 1e-12);
}

TEST(Gnss, RhoCheckFlagsOneMetreRegistrationError) {
  const Eigen::Vector3d d_gnss(0.1, 0.0, 0.0);
  EXPECT_FALSE(RegistrationDisagreesWithGnss(d_gnss + Eigen::Vector3d(0.2, 0, 0), d_gnss, 0.5));
  EXPECT_TRUE(RegistrationDisagreesWithGnss(d_gnss + Eigen::Vector3d(0, 1.0, 0), d_gnss, 0.5));
}

TEST(Gnss, StatusSigmaFloorsCovariance) {
  Config c;
  GnssFix f;
  f.position_cov_enu_m2 = Eigen::Matrix3d::Identity() * 1e-6;
  f.status = GnssStatus::kFixed;
  EXPECT_DOUBLE_EQ(GnssSigma(c, f), c.gnss.sigma_fixed_m);
  f.status = GnssStatus::kFloat;
  EXPECT_DOUBLE_EQ(GnssSigma(c, f), c.gnss.sigma_float_m);
  f.position_cov_enu_m2 = Eigen::Matrix3d::Identity() * 4.0;
  EXPECT_DOUBLE_EQ(GnssSigma(c, f), 2.0);
}

TEST(Gnss, AlignmentRecoversYawAndTranslationFromTracks) {
  const double yaw = 0.7;
  const Eigen::Vector3d t(3.0, -2.0, 0.4);
  Eigen::Isometry3d T_w_g = Eigen::Isometry3d::Identity();
  T_w_g.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T_w_g.translation() = t;
  worlds::Rng rng(11);
  EnuAlignment a;
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d p_w(0.2 * i, 0.5 * std::sin(0.1 * i), 0.0);
    const Eigen::Vector3d p_g =
        T_w_g.inverse() * p_w + Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()) * 0.02;
    a.AddPair(0.1 * i, p_g, p_w, 0.02, {5.0, 1000.0, 0.0});
    if (i < 20) {
      EXPECT_FALSE(a.has_yaw()) << i;  // 5 m baseline not reached before i = 25
    }
  }
  ASSERT_TRUE(a.has_yaw());
  EXPECT_NEAR(a.yaw_rad(), yaw, 0.01);
  EXPECT_LT((a.T_world_enu().translation() - t).norm(), 0.05);
}

// Fixes stamped 0.11 s after their epoch (a receiver's output delay, PX4's EKF2_GPS_DELAY
// default) trail the odometry's antenna on the move: 2 s at rest, then 1 m/s along x. Fitted
// with the translation, the latency is found and the translation is the one the fixes at rest
// give; with no latency (the paper's fit), the translation takes the trail, 8 cm along x.
TEST(Gnss, AlignmentFitsTheFixLatencyApartFromTheTranslation) {
  const double latency = 0.11;
  const Eigen::Vector3d t(3.0, -2.0, 0.4);
  const auto along = [](double time) {
    return Eigen::Vector3d(std::max(0.0, time - 2.0), 0.0, 0.0);
  };
  worlds::Rng rng(5);
  EnuAlignment fitted, plain;
  for (int i = 0; i < 120; ++i) {
    const double time = 0.1 * i;
    const Eigen::Vector3d noise = Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()) * 0.01;
    const Eigen::Vector3d p_g = along(time - latency) - t + noise;  // T_W_G: a translation t
    fitted.AddPair(time, p_g, along(time), 0.01, {5.0, 1000.0, 0.1});
    plain.AddPair(time, p_g, along(time), 0.01, {5.0, 1000.0, 0.0});
  }
  ASSERT_TRUE(fitted.has_yaw());
  EXPECT_NEAR(fitted.latency_s(), latency, 0.01);
  EXPECT_GT(fitted.latency_var_s2(), 0.0);
  EXPECT_LT((fitted.T_world_enu().translation() - t).norm(), 0.01);
  EXPECT_GT((plain.T_world_enu().translation() - t).x(), 0.05);  // the trail, taken for T_W_G
  EXPECT_DOUBLE_EQ(plain.latency_s(), 0.0);
}

}  // namespace
}  // namespace fusion
