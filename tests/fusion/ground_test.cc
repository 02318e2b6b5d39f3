// Tests fusion/ground (ground points and normals of one scan) and the ground residuals of
// fusion/registration on ray-cast 16-beam scans of a synthetic orchard.
#include "fusion/ground.h"

#include <gtest/gtest.h>

#include "fusion/registration.h"
#include "tests/fusion/synthetic.h"

namespace fusion {
namespace {

double AngleDeg(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  return std::acos(std::min(1.0f, std::abs(a.normalized().dot(b.normalized())))) * 180.0 /
         glio::units::kPi;
}

// One static 16-beam scan of a 6-row orchard from the body pose T, in W = `T_w_scene` * scene.
struct WorldScan {
  std::vector<Eigen::Vector3f> points;
  Eigen::Vector3f lidar = Eigen::Vector3f::Zero();
  Eigen::Vector3f up = Eigen::Vector3f::UnitZ();  // body z in W
  std::vector<float> scene_z;                     // each point's height in the scene (ground at 0)
};

WorldScan Scan(const testing::Scene& scene,
               const Eigen::Isometry3d& T_scene_body,
               const Eigen::Isometry3d& T_w_scene = Eigen::Isometry3d::Identity()) {
  const Extrinsics ex;
  testing::LidarModel lidar;
  const PointCloud c = testing::CastScan(
      scene, [&](double) { return T_scene_body; }, ex, lidar, 0.0);
  WorldScan s;
  const Eigen::Isometry3d T_scene_lidar = T_scene_body * ex.T_body_lidar;
  for (const Eigen::Vector3f& p : c.points_lidar) {
    const Eigen::Vector3d ps = T_scene_lidar * p.cast<double>();
    s.points.push_back((T_w_scene * ps).cast<float>());
    s.scene_z.push_back(static_cast<float>(ps.z()));
  }
  s.lidar = (T_w_scene * T_scene_lidar).translation().cast<float>();
  s.up = (T_w_scene.linear() * T_scene_body.linear().col(2)).cast<float>();
  return s;
}

testing::Scene Orchard() { return testing::MakeOrchard(6, 3.5, 1.2, -30, 30, true, 4); }

TEST(Ground, FlatGroundIsGroundWithUpNormalAndTreesAreNot) {
  const WorldScan s = Scan(Orchard(), MakePose({0.3, 0.0, 0.7}, 0.0, 0.0, 0.1));
  GroundClassifier ground;
  ground.Estimate(s.points, s.lidar, s.up, 60.0f);
  int ground_total = 0, ground_found = 0, above_total = 0, above_found = 0, within_1deg = 0;
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    const Eigen::Vector3f n = ground.NormalAt(s.points[i]);
    if (s.scene_z[i] < 0.01f) {
      ++ground_total;
      if (!n.isZero()) {
        ++ground_found;
        // A cell whose only points are one ring and the low hits of a trunk row fits a plane
        // tilted by a few degrees; the plane of a cell with ground seen around is exact.
        ASSERT_LT(AngleDeg(n, Eigen::Vector3f::UnitZ()), 5.0) << "point " << i;
        within_1deg += AngleDeg(n, Eigen::Vector3f::UnitZ()) < 1.0;
      }
    } else if (s.scene_z[i] > 0.3f) {  // trunks above their foot, canopies
      ++above_total;
      above_found += !n.isZero();
    }
  }
  ASSERT_GT(ground_total, 2000);
  ASSERT_GT(above_total, 1000);
  EXPECT_GT(ground_found, 0.95 * ground_total);
  EXPECT_GT(within_1deg, 0.95 * ground_found);
  // Only the low hits of trunk rows with no ground seen between them pass for ground.
  EXPECT_LT(above_found, above_total / 50);
  EXPECT_GE(ground.NumGroundPoints(), static_cast<std::size_t>(ground_found));
}

TEST(Ground, SlopedGroundGivesItsNormalAndSteepGroundIsNotGround) {
  // The whole scene tilted by 8 deg about W's y axis: ground normal (sin 8, 0, cos 8) in W.
  const Eigen::Isometry3d T_pose = MakePose({0.0, 0.0, 0.7}, 0.0, 0.0, 0.0);
  const Eigen::Isometry3d tilt =
      MakePose({0.0, 0.0, 0.0}, 0.0, -8.0 * glio::units::kPi / 180.0, 0.0);
  const WorldScan s = Scan(Orchard(), T_pose, tilt);
  GroundClassifier ground;
  ground.Estimate(s.points, s.lidar, s.up, 60.0f);
  const Eigen::Vector3f expected = (tilt.linear() * Eigen::Vector3d::UnitZ()).cast<float>();
  int near_found = 0, near_total = 0, within_1deg = 0;
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    if (s.scene_z[i] > 0.01f || (s.points[i] - s.lidar).norm() > 15.0f) continue;
    ++near_total;
    const Eigen::Vector3f n = ground.NormalAt(s.points[i]);
    if (n.isZero()) continue;
    ++near_found;
    ASSERT_LT(AngleDeg(n, expected), 5.0) << "point " << i;
    within_1deg += AngleDeg(n, expected) < 1.0;
  }
  EXPECT_GT(near_found, 0.9 * near_total);
  EXPECT_GT(within_1deg, 0.95 * near_found);
  // 40 deg is beyond max_tilt_deg (30): no point is ground.
  const Eigen::Isometry3d steep =
      MakePose({0.0, 0.0, 0.0}, 0.0, -40.0 * glio::units::kPi / 180.0, 0.0);
  const WorldScan t = Scan(Orchard(), T_pose, steep);
  ground.Estimate(t.points, t.lidar, t.up, 60.0f);
  int steep_found = 0;
  for (const Eigen::Vector3f& p : t.points) steep_found += !ground.NormalAt(p).isZero();
  EXPECT_LT(steep_found, static_cast<int>(t.points.size() / 100));
}

TEST(Ground, RegistrationOnGroundRingsIsNotPulledBack) {
  // The map is one 16-beam scan from A; the source is the scan from B, 0.3 m ahead, placed at
  // its true pose. Point-to-point matches the ground rings to A's rings and moves the source back
  // toward A; with the ground residuals the trees keep it at B.
  testing::Scene scene = testing::MakeOrchard(2, 3.5, 6.0, -30, 30, false, 8);  // sparse poles
  const Eigen::Isometry3d A = MakePose({0.0, 0.0, 0.7}, 0.0, 0.0, 0.0);
  const Eigen::Isometry3d B = MakePose({0.3, 0.0, 0.7}, 0.0, 0.0, 0.0);
  const WorldScan a = Scan(scene, A), b = Scan(scene, B);
  VoxelMap map(0.5, 20);
  map.AddPoints(a.points);
  std::vector<std::uint32_t> all(b.points.size()), kept;
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<std::uint32_t>(i);
  VoxelSet set;
  VoxelSubsample(b.points, all, 0.75, &set, &kept);
  std::vector<Eigen::Vector3f> source, normals;
  GroundClassifier ground;
  ground.Estimate(b.points, b.lidar, b.up, 60.0f);
  for (std::uint32_t i : kept) {
    source.push_back(b.points[i]);
    normals.push_back(ground.NormalAt(b.points[i]));
  }
  IcpConfig cfg;
  cfg.max_iterations = 50;
  const IcpResult plain = AlignPointsToMap(source, map, 0.5, cfg);
  const IcpResult with_ground =
      AlignPointsToMap(source, map, 0.5, cfg, Eigen::Isometry3d::Identity(), &normals);
  ASSERT_TRUE(with_ground.ok);
  SCOPED_TRACE(::testing::Message() << "point-to-point moved the source by "
                                    << plain.T_correction.translation().transpose());
  EXPECT_GT(with_ground.ground_correspondences, with_ground.correspondences / 3);
  EXPECT_LT(with_ground.T_correction.translation().norm(), 0.02);
  EXPECT_LT(Eigen::AngleAxisd(with_ground.T_correction.linear()).angle() * 180.0 / glio::units::kPi,
            0.1);
}

}  // namespace
}  // namespace fusion
