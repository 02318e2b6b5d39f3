// Tests fusion/registration and fusion/voxel_map: voxel subsampling keeps the first point of each
// voxel, voxel-hash nearest neighbour equals brute force, ICP recovers a known transform between
// two synthetic scans of cylinders + ground, and tau follows Eqs. (11)-(12).
#include "fusion/registration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <tuple>

#include "tests/fusion/synthetic.h"

namespace fusion {
namespace {

// A point uniform in the box +- half.
Eigen::Vector3f UniformPoint(worlds::Rng& rng, const Eigen::Vector3d& half) {
  const double x = rng.Uniform(-half.x(), half.x());
  const double y = rng.Uniform(-half.y(), half.y());
  const double z = rng.Uniform(-half.z(), half.z());
  return Eigen::Vector3d(x, y, z).cast<float>();
}

std::vector<Eigen::Vector3f> UniformPoints(worlds::Rng& rng, int n, const Eigen::Vector3d& half) {
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < n; ++i) pts.push_back(UniformPoint(rng, half));
  return pts;
}

// The list of anchor i answers query q as the map's own search does, bit for bit.
::testing::AssertionResult ListAnswersAsTheMap(const VoxelMap& map,
                                               const NearbyPoints& near,
                                               std::size_t i,
                                               const Eigen::Vector3f& q,
                                               float tau) {
  Eigen::Vector3f expected, got;
  float expected_d2 = -1.0f, got_d2 = -1.0f;
  const bool found = map.Nearest(q, tau, &expected, &expected_d2);
  if (near.Nearest(map, i, q, tau, &got, &got_d2) != found) {
    return ::testing::AssertionFailure() << "anchor " << i << ": found " << !found;
  }
  if (found && (got != expected || got_d2 != expected_d2)) {
    return ::testing::AssertionFailure()
           << "anchor " << i << " query " << q.transpose() << ": " << got.transpose() << " ("
           << got_d2 << ") instead of " << expected.transpose() << " (" << expected_d2 << ")";
  }
  return ::testing::AssertionSuccess();
}

// KISS-ICP's subsampling keeps the first point of each voxel, in input order, whatever the rings
// say (the ring shortcut only skips probes) and however often a set is reused (the candidate list
// and the table grow past their first sizes).
TEST(VoxelSubsample, KeepsTheFirstPointOfEachVoxelInOrder) {
  worlds::Rng rng(11);
  VoxelSet set;  // one set for every call, as the odometry's scratch
  for (int n : {50, 3000, 40000}) {
    // Runs of nearby points on 16 interleaved rings, so the ring shortcut fires.
    std::vector<Eigen::Vector3f> points;
    std::vector<std::uint16_t> rings;
    Eigen::Vector3f walk[16];
    for (auto& w : walk) w = UniformPoint(rng, {20.0, 20.0, 3.0});
    for (int i = 0; i < n; ++i) {
      const int r = i % 16;
      walk[r] += UniformPoint(rng, {0.08, 0.08, 0.02});
      points.push_back(walk[r]);
      rings.push_back(static_cast<std::uint16_t>(r));
    }
    std::vector<std::uint32_t> all;
    for (int i = 0; i < n; i += (i % 7 == 3) ? 2 : 1) all.push_back(static_cast<std::uint32_t>(i));
    const double v = 0.25;
    std::vector<std::uint32_t> expected;
    std::set<std::tuple<int, int, int>> seen;
    for (std::uint32_t i : all) {
      const Eigen::Vector3f& p = points[i];
      const auto cell = std::make_tuple(static_cast<int>(std::floor(p.x() / v)),
                                        static_cast<int>(std::floor(p.y() / v)),
                                        static_cast<int>(std::floor(p.z() / v)));
      if (seen.insert(cell).second) expected.push_back(i);
    }
    std::vector<std::uint32_t> kept, kept_by_ring;
    VoxelSubsample(points, all, v, &set, &kept);
    VoxelSubsample(points, all, v, &set, &kept_by_ring, &rings);
    EXPECT_EQ(kept, expected) << n << " points";
    EXPECT_EQ(kept_by_ring, expected) << n << " points, by ring";
  }
}

TEST(VoxelMap, NearestEqualsBruteForce) {
  worlds::Rng rng(5);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 2000; ++i) {
    pts.emplace_back(rng.Uniform(-5, 5), rng.Uniform(-5, 5), rng.Uniform(-1, 1));
  }
  VoxelMap map(0.5, 400);  // large capacity: every point kept when spaced >= v / sqrt(N)
  map.AddPoints(pts);
  const std::vector<Eigen::Vector3f> stored = map.Points();
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3f q(static_cast<float>(rng.Uniform(-5, 5)),
                            static_cast<float>(rng.Uniform(-5, 5)),
                            static_cast<float>(rng.Uniform(-1, 1)));
    const float radius = static_cast<float>(rng.Uniform(0.05, 1.2));
    float best = radius * radius;
    bool found = false;
    for (const Eigen::Vector3f& p : stored) {
      if ((p - q).squaredNorm() < best) {
        best = (p - q).squaredNorm();
        found = true;
      }
    }
    Eigen::Vector3f nn;
    float d2 = 0.0f;
    ASSERT_EQ(map.Nearest(q, radius, &nn, &d2), found) << "query " << i;
    if (found) {
      ASSERT_FLOAT_EQ(d2, best) << "query " << i;
    }
  }
}

// The correspondence lists of ICP's later iterations: for queries moved from their anchors by
// less and by more than the lists cover, the same point and squared distance as the map's own
// search, bit for bit, also between two equally near points of different voxels.
TEST(NearbyPoints, NearestEqualsTheMapsSearch) {
  worlds::Rng rng(11);
  std::vector<Eigen::Vector3f> pts = UniformPoints(rng, 3000, {4, 4, 1});
  // A tie across a voxel face (voxel 0.5 m): both points 0.125 m from the query below, exactly.
  pts.emplace_back(8.375f, 0.25f, 0.25f);
  pts.emplace_back(8.625f, 0.25f, 0.25f);
  VoxelMap map(0.5, 20);
  map.AddPoints(pts);
  const float tau = 0.2f;
  NearbyPoints near;
  near.Reset(map, 1.5f * tau);
  std::vector<Eigen::Vector3f> anchors = UniformPoints(rng, 400, {4, 4, 1});
  anchors.emplace_back(8.5f, 0.25f, 0.25f);
  for (const Eigen::Vector3f& a : anchors) near.Add(a);
  ASSERT_EQ(near.size(), anchors.size());
  int from_lists = 0;
  for (std::size_t i = 0; i < anchors.size(); ++i) {
    // Moves of up to 0.2 m: those under 0.1 m (the lists' reach) use the lists, others the map.
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3f move = i + 1 == anchors.size() && k == 0
                                       ? Eigen::Vector3f::Zero()
                                       : UniformPoint(rng, Eigen::Vector3d::Constant(0.115));
      if (move.norm() <= 0.5f * tau) ++from_lists;
      ASSERT_TRUE(ListAnswersAsTheMap(map, near, i, anchors[i] + move, tau));
    }
  }
  EXPECT_GT(from_lists, 400);
  Eigen::Vector3f tie;
  float tie_d2 = 0.0f;
  ASSERT_TRUE(near.Nearest(map, anchors.size() - 1, anchors.back(), tau, &tie, &tie_d2));
  EXPECT_EQ(tie, Eigen::Vector3f(8.375f, 0.25f, 0.25f));
  EXPECT_EQ(tie_d2, 0.125f * 0.125f);
}

// The same in a map as dense as a 128-beam orchard map (voxels full at 20 points), where the
// lists are long and scanned by shells: every answer equals the map's, bit for bit. The lists
// are gathered by AddAll (ICP's way, each anchor's voxels prefetched during the previous one),
// in two calls, so the second continues the first's indices.
TEST(NearbyPoints, NearestEqualsTheMapsSearchInADenseMap) {
  worlds::Rng rng(13);
  VoxelMap map(0.5, 20);
  map.AddPoints(UniformPoints(rng, 40000, {3, 3, 0.5}));
  const float tau = 0.3f;
  NearbyPoints near;
  near.Reset(map, 1.25f * tau);
  const std::vector<Eigen::Vector3f> anchors = UniformPoints(rng, 300, {3, 3, 0.5});
  near.AddAll(anchors.data(), 120);
  near.AddAll(anchors.data() + 120, anchors.size() - 120);
  ASSERT_EQ(near.size(), anchors.size());
  NearbyPoints one_by_one;
  one_by_one.Reset(map, 1.25f * tau);
  for (const Eigen::Vector3f& a : anchors) one_by_one.Add(a);
  EXPECT_EQ(near.listed_points(), one_by_one.listed_points());
  EXPECT_GT(near.listed_points(), 16u * anchors.size());  // long lists on average
  for (std::size_t i = 0; i < anchors.size(); ++i) {
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3f q = anchors[i] + UniformPoint(rng, Eigen::Vector3d::Constant(0.03));
      ASSERT_TRUE(ListAnswersAsTheMap(map, near, i, q, tau));
    }
  }
}

// A long list is scanned shell by shell outwards from its anchor, so of two points equally near
// the query the one nearer the anchor is seen first; the map's search keeps the one first in its
// voxel order, and so must the list. Here that one lies in a farther shell: 0.175 m from the
// anchor against 0.075 m, both exactly 0.125 m from the query; 16 more points 0.2 m above and
// below make the list long enough for shells.
TEST(NearbyPoints, EquallyNearPointsInDifferentShellsGoToTheMapsChoice) {
  std::vector<Eigen::Vector3f> pts{Eigen::Vector3f(8.375f, 0.25f, 0.25f),
                                   Eigen::Vector3f(8.625f, 0.25f, 0.25f)};
  for (float x : {8.36f, 8.48f, 8.56f, 8.68f}) {
    for (float y : {0.20f, 0.32f}) {
      for (float z : {0.05f, 0.45f}) pts.emplace_back(x, y, z);
    }
  }
  VoxelMap map(0.5, 20);
  map.AddPoints(pts);
  NearbyPoints near;
  const float tau = 0.2f;
  near.Reset(map, 1.5f * tau);
  near.Add(Eigen::Vector3f(8.55f, 0.25f, 0.25f));
  ASSERT_EQ(near.listed_points(), pts.size());
  const Eigen::Vector3f q(8.5f, 0.25f, 0.25f);
  Eigen::Vector3f expected, got;
  float expected_d2 = 0.0f, got_d2 = 0.0f;
  ASSERT_TRUE(map.Nearest(q, tau, &expected, &expected_d2));
  ASSERT_EQ(expected, Eigen::Vector3f(8.375f, 0.25f, 0.25f));
  ASSERT_TRUE(near.Nearest(map, 0, q, tau, &got, &got_d2));
  EXPECT_EQ(got, expected);
  EXPECT_EQ(got_d2, expected_d2);
}

// A wide radius in a dense map would list thousands of points per anchor: such an anchor keeps
// no list (memory stays bounded) and its queries still get the map's answer.
TEST(NearbyPoints, AnAnchorWithTooManyPointsNearItKeepsNoList) {
  worlds::Rng rng(12);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 3000; ++i) {
    pts.emplace_back(rng.Uniform(0, 1), rng.Uniform(0, 1), rng.Uniform(0, 1));
  }
  pts.emplace_back(5.2f, 0.2f, 0.2f);  // a lone point: its anchor keeps a list of one
  VoxelMap map(0.5, 400);
  map.AddPoints(pts);
  NearbyPoints near;
  near.Reset(map, 1.5f);
  near.Add(Eigen::Vector3f(0.5f, 0.5f, 0.5f));
  EXPECT_EQ(near.listed_points(), 0u);
  near.Add(Eigen::Vector3f(5.3f, 0.3f, 0.3f));
  EXPECT_EQ(near.listed_points(), 1u);
  const Eigen::Vector3f q(0.55f, 0.5f, 0.45f);
  Eigen::Vector3f expected, got;
  float expected_d2 = 0.0f, got_d2 = 0.0f;
  ASSERT_TRUE(map.Nearest(q, 1.0f, &expected, &expected_d2));
  ASSERT_TRUE(near.Nearest(map, 0, q, 1.0f, &got, &got_d2));
  EXPECT_EQ(got, expected);
  EXPECT_EQ(got_d2, expected_d2);
  ASSERT_TRUE(near.Nearest(map, 1, Eigen::Vector3f(5.3f, 0.3f, 0.3f), 1.0f, &got, &got_d2));
  EXPECT_EQ(got, Eigen::Vector3f(5.2f, 0.2f, 0.2f));
}

// Lists gathered before the map changed (a scan added, far voxels removed) would answer for the
// old map: the queries go to the map as it is now, as they do for another map.
TEST(NearbyPoints, AChangedMapIsSearchedAsItIsNow) {
  VoxelMap map(0.5, 20);
  map.AddPoints({Eigen::Vector3f(0.30f, 0.2f, 0.2f)});
  NearbyPoints near;
  near.Reset(map, 0.3f);
  const Eigen::Vector3f q(0.45f, 0.2f, 0.2f);
  near.Add(q);
  Eigen::Vector3f nn;
  float d2 = 0.0f;
  ASSERT_TRUE(near.Nearest(map, 0, q, 0.2f, &nn, &d2));
  EXPECT_EQ(nn, Eigen::Vector3f(0.30f, 0.2f, 0.2f));
  map.AddPoints({Eigen::Vector3f(0.55f, 0.2f, 0.2f)});  // nearer, in the next voxel, not listed
  ASSERT_TRUE(near.Nearest(map, 0, q, 0.2f, &nn, &d2));
  EXPECT_EQ(nn, Eigen::Vector3f(0.55f, 0.2f, 0.2f));
  VoxelMap other(0.5, 20);
  EXPECT_FALSE(near.Nearest(other, 0, q, 0.2f, &nn, &d2));
}

TEST(VoxelMap, CapsPointsPerVoxelAndRemovesFarVoxels) {
  VoxelMap map(1.0, 5);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 100; ++i) pts.emplace_back(0.01f * static_cast<float>(i), 0.5f, 0.5f);
  map.AddPoints(pts);
  EXPECT_EQ(map.NumVoxels(), 1u);
  EXPECT_LE(map.NumPoints(), 5u);
  map.AddPoints({Eigen::Vector3f(50.5f, 0.5f, 0.5f)});
  EXPECT_EQ(map.NumVoxels(), 2u);
  map.RemoveFar(Eigen::Vector3f::Zero(), 10.0f);
  EXPECT_EQ(map.NumVoxels(), 1u);
  Eigen::Vector3f nn;
  float d2;
  EXPECT_TRUE(map.Nearest(Eigen::Vector3f(0.2f, 0.5f, 0.5f), 0.3f, &nn, &d2));
  EXPECT_FALSE(map.Nearest(Eigen::Vector3f(50.5f, 0.5f, 0.5f), 0.3f, &nn, &d2));
}

// The local map's memory is bounded by the area within the removal radius, not by the distance
// driven: 2 km of scans (a 60 m disc of ground and posts around each pose, pruned every 2 m as
// the core does) end with the same footprint as the first 200 m.
TEST(VoxelMap, MemoryStaysBoundedOverALongDrive) {
  VoxelMap map(0.5, 20);
  worlds::Rng rng(3);
  std::size_t bytes_at_200m = 0, voxels_at_200m = 0, max_bytes_after = 0;
  std::vector<Eigen::Vector3f> scan;
  for (int step = 0; step <= 1000; ++step) {
    const float x = 2.0f * static_cast<float>(step);
    scan.clear();
    for (int i = 0; i < 4000; ++i) {
      const float r = static_cast<float>(rng.Uniform(1.0, 60.0));
      const float a = static_cast<float>(rng.Uniform(0.0, 2.0 * glio::units::kPi));
      scan.emplace_back(x + r * std::cos(a), r * std::sin(a), 0.0f);
    }
    for (int post = -30; post <= 30; post += 3) {
      for (float z = 0.0f; z < 2.0f; z += 0.1f)
        scan.emplace_back(x + static_cast<float>(post), 1.75f, z);
    }
    map.AddPoints(scan);
    map.RemoveFar(Eigen::Vector3f(x, 0.0f, 0.0f), 60.0f);
    if (step == 100) {
      bytes_at_200m = map.MemoryBytes();
      voxels_at_200m = map.NumVoxels();
    } else if (step > 100) {
      max_bytes_after = std::max(max_bytes_after, map.MemoryBytes());
    }
  }
  ASSERT_GT(voxels_at_200m, 10000u);
  EXPECT_LT(map.NumVoxels(), voxels_at_200m * 12 / 10);
  EXPECT_LE(max_bytes_after, bytes_at_200m * 2);  // vectors may double their capacity once
}

TEST(Registration, IcpRecoversKnownTransform) {
  const testing::Scene scene = testing::MakeOrchard(4, 3.5, 1.5, -20, 20, false, 9);
  // Target: a dense sampling of the scene (ground grid and trunk surfaces) within 25 m.
  std::vector<Eigen::Vector3f> target;
  for (double x = -13; x <= 13; x += 0.04) {
    for (double y = -13; y <= 13; y += 0.04) target.emplace_back(x, y, 0.0);
  }
  for (const testing::Cylinder& c : scene.cylinders) {
    for (double z = c.z0; z <= c.z1; z += 0.02) {
      for (int k = 0; k < 36; ++k) {
        const double a = 2 * glio::units::kPi * k / 36;
        target.emplace_back(c.x + c.radius * std::cos(a), c.y + c.radius * std::sin(a), z);
      }
    }
  }
  VoxelMap map(0.5, 400);
  map.AddPoints(target);
  // Source: a 32-beam scan from a known pose, subsampled like the pipeline's registration set.
  const Extrinsics ex;
  Eigen::Isometry3d T_true = MakePose({0.4, 1.75, 0.8}, 0.01, -0.005, 0.2);
  testing::LidarModel lidar;
  lidar.rings = 32;
  lidar.columns = 1000;
  lidar.vfov_min_deg = -25;
  lidar.max_range_m = 12.0;
  const PointCloud scan = testing::CastScan(
      scene, [&](double) { return T_true; }, ex, lidar, 0.0);
  std::vector<std::uint32_t> all(scan.size()), kept;
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<std::uint32_t>(i);
  VoxelSet set;
  VoxelSubsample(scan.points_lidar, all, 0.3, &set, &kept);
  // The prior is off by (0.15, -0.1, 0.03) m and 1 deg of yaw.
  const Eigen::Isometry3d T_prior = MakePose({0.15, -0.1, 0.03}, 0.0, 0.0, 0.0175) * T_true;
  std::vector<Eigen::Vector3f> source;
  for (std::uint32_t i : kept)
    source.push_back((T_prior * scan.points_lidar[i].cast<double>()).cast<float>());
  IcpConfig cfg;
  cfg.max_iterations = 30;
  cfg.convergence = 1e-7;
  // Coarse (tau covering the prior's error) then fine, as the adaptive threshold shrinks.
  const IcpResult coarse = AlignPointsToMap(source, map, 0.6, cfg);
  ASSERT_TRUE(coarse.ok);
  const IcpResult r = AlignPointsToMap(source, map, 0.1, cfg, coarse.T_correction);
  ASSERT_TRUE(r.ok);
  const Eigen::Isometry3d T_est = r.T_correction * T_prior;
  const Eigen::Isometry3d err = T_true.inverse() * T_est;
  SCOPED_TRACE(::testing::Message() << "err t " << err.translation().transpose() << " r "
                                    << Eigen::AngleAxisd(err.linear()).axis().transpose());
  EXPECT_LT(err.translation().norm(), 0.01);
  EXPECT_LT(Eigen::AngleAxisd(err.linear()).angle() * 180.0 / glio::units::kPi, 0.05);
  EXPECT_GT(r.correspondences, 200);
}

TEST(Registration, TauFollowsEquations11And12) {
  const double r_max = 60.0;
  const Eigen::Isometry3d T = MakePose({0.03, -0.04, 0.0}, 0.0, 0.0, 0.002);
  EXPECT_NEAR(PointDisplacementBound(T, r_max), 2 * r_max * std::sin(0.001) + 0.05, 1e-12);
  EXPECT_NEAR(CorrespondenceThreshold(0.3, 0.4), 0.5, 1e-12);
  AdaptiveThreshold th(r_max, 0.1, 0.5);
  EXPECT_NEAR(th.Tau(), std::sqrt(0.25 + 0.01), 1e-12);  // before any deviation
  th.Update(MakePose({0.03, 0.04, 0.0}, 0, 0, 0));       // delta 0.05
  th.Update(MakePose({0.0, 0.0, 0.0}, 0, 0, 0.001));     // delta 2 r_max sin(0.0005)
  const double d2 = 2 * r_max * std::sin(0.0005);
  const double dp = std::sqrt((0.05 * 0.05 + d2 * d2) / 2.0);
  EXPECT_NEAR(th.DeltaP(), dp, 1e-12);
  EXPECT_NEAR(th.Tau(), std::sqrt(dp * dp + 0.01), 1e-12);
}

}  // namespace
}  // namespace fusion
