// Tests replay/gnss_frame: a core's scan poses in W taken into the orchard frame through its own
// T_W_G and GNSS origin, against poses whose place on the Earth is known.
#include "replay/gnss_frame.h"

#include <gtest/gtest.h>

#include <GeographicLib/LocalCartesian.hpp>

#include "fusion/gnss.h"

namespace replay {
namespace {

// A drive along the orchard's x at 1 m/s from (20, 10, 1) m, ten scans a second. The core's G
// is the Gauss-Krueger plane about its first fix, 3 m from the world's origin elsewhere in the
// orchard, and W is G turned by 0.6 rad and moved (T_W_G). The first two scans come before the
// core knew T_W_G's yaw: they held a wrong one, identity.
TEST(GnssFrame, ScanPosesGoBackToTheOrchardThroughTheCoresOwnAlignment) {
  const fusion::Geodetic world{48.2, 16.3, 180.0};
  const GeographicLib::LocalCartesian orchard(world.lat_deg, world.lon_deg, world.alt_m);
  fusion::Geodetic origin;
  orchard.Reverse(3.0, -1.0, 0.5, origin.lat_deg, origin.lon_deg, origin.alt_m);
  const fusion::GaussKruger plane(origin.lat_deg, origin.lon_deg, origin.alt_m);
  Eigen::Isometry3d T_world_enu = Eigen::Isometry3d::Identity();
  T_world_enu.linear() = Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T_world_enu.translation() = Eigen::Vector3d(-4.0, 2.0, 0.3);
  const Eigen::Quaterniond heading(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()));

  std::vector<fusion::StampedPose> poses;
  std::vector<fusion::ScanRecord> records;
  std::vector<Eigen::Vector3d> truth;
  for (int i = 0; i < 50; ++i) {
    const double t = 0.1 * i;
    truth.emplace_back(20.0 + t, 10.0, 1.0);
    double lat = 0.0, lon = 0.0, alt = 0.0;
    orchard.Reverse(truth.back().x(), truth.back().y(), truth.back().z(), lat, lon, alt);
    Eigen::Isometry3d T_enu_body = Eigen::Isometry3d::Identity();
    T_enu_body.translation() = plane.Forward(lat, lon, alt);
    T_enu_body.linear() = heading.toRotationMatrix();
    fusion::ScanRecord r;
    r.t_end_s = t;
    r.gnss_yaw_known = i >= 2;
    r.T_world_enu = r.gnss_yaw_known ? T_world_enu : Eigen::Isometry3d::Identity();
    records.push_back(r);
    poses.push_back({t, T_world_enu * T_enu_body});
  }
  const reports::Trajectory est = EstimateInGnssFrame(poses, records, origin, world);
  ASSERT_EQ(est.size(), poses.size());
  for (std::size_t i = 0; i < est.size(); ++i) {
    EXPECT_LT((est.position_m[i] - truth[i]).norm(), 1e-3) << i;  // the first two too
    EXPECT_LT(est.rotation[i].angularDistance(heading), 1e-9) << i;
  }
  // A core that never had T_W_G's yaw has no estimate in the GNSS frame.
  for (fusion::ScanRecord& r : records) r.gnss_yaw_known = false;
  EXPECT_TRUE(EstimateInGnssFrame(poses, records, origin, world).empty());
}

}  // namespace
}  // namespace replay
