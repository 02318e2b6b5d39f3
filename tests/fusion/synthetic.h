// Synthetic data for the fusion tests and benchmarks: an orchard of vertical cylinders (trunks)
// with porous spherical canopies over a flat ground, a ray-cast spinning LiDAR moving along an
// analytic trajectory (per-column time stamps, so scans carry real motion distortion), exact IMU
// samples from the trajectory's derivatives, and GNSS fixes from the same trajectory.
#pragma once

#include <Eigen/Geometry>
#include <GeographicLib/TransverseMercator.hpp>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "common/units.h"
#include "fusion/extrinsics.h"
#include "fusion/gnss.h"
#include "fusion/imu.h"
#include "fusion/types.h"
#include "worlds/rng.h"

namespace fusion::testing {

constexpr double kGravity = 9.80665;

struct Cylinder {
  double x = 0.0, y = 0.0, radius = 0.06, z0 = 0.0, z1 = 1.0;
};
struct Blob {
  double x = 0.0, y = 0.0, z = 1.5, radius = 0.6, porosity = 0.3;
};

struct Scene {
  std::vector<Cylinder> cylinders;
  std::vector<Blob> blobs;
  bool ground = true;

  // Distance of a world point to the nearest surface (ground, trunk side, canopy sphere).
  double SurfaceDistance(const Eigen::Vector3d& p) const {
    double best = ground ? std::abs(p.z()) : std::numeric_limits<double>::infinity();
    for (const Cylinder& c : cylinders) {
      const double dr = std::abs(std::hypot(p.x() - c.x, p.y() - c.y) - c.radius);
      const double dz = std::max({0.0, c.z0 - p.z(), p.z() - c.z1});
      best = std::min(best, std::hypot(dr, dz));
    }
    for (const Blob& b : blobs) {
      best = std::min(best, std::abs((p - Eigen::Vector3d(b.x, b.y, b.z)).norm() - b.radius));
    }
    return best;
  }
};

// Rows along x, `rows` of them `row_spacing` apart (first at y = -row_spacing / 2), trees every
// `tree_spacing` from x = x0 to x1, positions jittered.
inline Scene MakeOrchard(int rows,
                         double row_spacing,
                         double tree_spacing,
                         double x0,
                         double x1,
                         bool canopies,
                         std::uint64_t seed) {
  worlds::Rng rng(seed);
  Scene s;
  for (int r = 0; r < rows; ++r) {
    const double y = (r - rows / 2) * row_spacing + 0.5 * row_spacing;
    for (double x = x0; x <= x1; x += tree_spacing) {
      Cylinder c;
      c.x = x + rng.Uniform(-0.1, 0.1);
      c.y = y + rng.Uniform(-0.08, 0.08);
      c.radius = rng.Uniform(0.05, 0.09);
      c.z1 = canopies ? 1.0 : rng.Uniform(1.5, 3.0);
      s.cylinders.push_back(c);
      if (canopies) {
        Blob b;
        b.x = c.x;
        b.y = c.y;
        b.z = rng.Uniform(1.6, 2.0);
        b.radius = rng.Uniform(0.5, 0.75);
        s.blobs.push_back(b);
      }
    }
  }
  return s;
}

// A pose as a function of time (T_world_body in the truth world frame).
using Trajectory = std::function<Eigen::Isometry3d(double)>;

inline Eigen::Vector3d LogSo3(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.axis() * aa.angle();
}

// Exact IMU sample at t (central differences of the analytic trajectory, h = 1e-4 s): specific
// force and rate of the IMU frame, lever arm included.
inline ImuSample ImuAt(const Trajectory& traj,
                       double t,
                       const Extrinsics& ex,
                       const Eigen::Vector3d& accel_bias = Eigen::Vector3d::Zero(),
                       const Eigen::Vector3d& gyro_bias = Eigen::Vector3d::Zero()) {
  const double h = 1e-4;
  auto imu_pose = [&](double tt) { return traj(tt) * ex.T_body_imu; };
  const Eigen::Isometry3d Tm = imu_pose(t - h), T0 = imu_pose(t), Tp = imu_pose(t + h);
  const Eigen::Vector3d a_world =
      (Tp.translation() - 2.0 * T0.translation() + Tm.translation()) / (h * h);
  const Eigen::Vector3d w_imu = LogSo3(Tm.linear().transpose() * Tp.linear()) / (2.0 * h);
  ImuSample s;
  s.t_s = t;
  s.accel_mps2 =
      T0.linear().transpose() * (a_world - Eigen::Vector3d(0, 0, -kGravity)) + accel_bias;
  s.gyro_radps = w_imu + gyro_bias;
  return s;
}

struct LidarModel {
  int rings = 16;
  int columns = 900;
  double vfov_min_deg = -15.0;
  double vfov_max_deg = 15.0;
  double period_s = 0.1;
  double max_range_m = 60.0;
};

inline bool Intersect(const Scene& scene,
                      const std::vector<int>& cyl_candidates,
                      const Eigen::Vector3d& o,
                      const Eigen::Vector3d& d,
                      double max_range,
                      double* t_hit) {
  double best = max_range;
  bool hit = false;
  if (scene.ground && d.z() < -1e-9) {
    const double t = -o.z() / d.z();
    if (t > 0.0 && t < best) {
      best = t;
      hit = true;
    }
  }
  const double a = d.x() * d.x() + d.y() * d.y();
  for (int i : cyl_candidates) {
    if (i >= 0) {
      const Cylinder& c = scene.cylinders[static_cast<std::size_t>(i)];
      if (a < 1e-12) continue;
      const double ox = o.x() - c.x, oy = o.y() - c.y;
      const double b = 2.0 * (ox * d.x() + oy * d.y());
      const double cc = ox * ox + oy * oy - c.radius * c.radius;
      const double disc = b * b - 4.0 * a * cc;
      if (disc < 0.0) continue;
      const double t = (-b - std::sqrt(disc)) / (2.0 * a);
      if (t <= 0.0 || t >= best) continue;
      const double z = o.z() + t * d.z();
      if (z < c.z0 || z > c.z1) continue;
      best = t;
      hit = true;
    } else {
      const Blob& bl = scene.blobs[static_cast<std::size_t>(-i - 1)];
      const Eigen::Vector3d oc = o - Eigen::Vector3d(bl.x, bl.y, bl.z);
      const double b = oc.dot(d);
      const double cc = oc.squaredNorm() - bl.radius * bl.radius;
      const double disc = b * b - cc;
      if (disc < 0.0) continue;
      const double t = -b - std::sqrt(disc);
      if (t <= 0.0 || t >= best) continue;
      // Porous canopy: a deterministic pattern of holes on the sphere.
      const Eigen::Vector3d p = o + t * d;
      const std::int64_t kx = static_cast<std::int64_t>(std::floor(p.x() * 8.0));
      const std::int64_t ky = static_cast<std::int64_t>(std::floor(p.y() * 8.0));
      const std::int64_t kz = static_cast<std::int64_t>(std::floor(p.z() * 8.0));
      std::uint64_t hsh = static_cast<std::uint64_t>(kx * 73856093 ^ ky * 19349663 ^ kz * 83492791);
      hsh = (hsh ^ (hsh >> 29)) * 0xBF58476D1CE4E5B9ull;
      if (static_cast<double>(hsh >> 40) / static_cast<double>(1ull << 24) < bl.porosity) continue;
      best = t;
      hit = true;
    }
  }
  *t_hit = best;
  return hit;
}

// Ray-casts one sweep starting at t_start: column c is fired at t_start + c / columns * period
// from the LiDAR pose at that time. Points in the LiDAR frame, per-point time offsets.
inline PointCloud CastScan(const Scene& scene,
                           const Trajectory& traj,
                           const Extrinsics& ex,
                           const LidarModel& m,
                           double t_start) {
  PointCloud cloud;
  cloud.t_start_s = t_start;
  const Eigen::Vector3d c0 = (traj(t_start) * ex.T_body_lidar).translation();
  // Azimuth buckets of candidates around the sweep's start position.
  constexpr int kBuckets = 720;
  std::vector<std::vector<int>> buckets(kBuckets);
  auto add = [&](int id, double x, double y, double radius) {
    const double dx = x - c0.x(), dy = y - c0.y();
    const double dist = std::hypot(dx, dy);
    if (dist - radius > m.max_range_m) return;
    const double az = std::atan2(dy, dx);
    const double half =
        dist <= radius + 0.3 ? glio::units::kPi : std::asin(std::min(1.0, (radius + 0.3) / dist));
    const int lo = static_cast<int>(
        std::floor((az - half + glio::units::kPi) / (2 * glio::units::kPi) * kBuckets));
    const int hi = static_cast<int>(
        std::floor((az + half + glio::units::kPi) / (2 * glio::units::kPi) * kBuckets));
    for (int b = lo; b <= hi; ++b)
      buckets[static_cast<std::size_t>(((b % kBuckets) + kBuckets) % kBuckets)].push_back(id);
  };
  for (std::size_t i = 0; i < scene.cylinders.size(); ++i) {
    add(static_cast<int>(i), scene.cylinders[i].x, scene.cylinders[i].y, scene.cylinders[i].radius);
  }
  for (std::size_t i = 0; i < scene.blobs.size(); ++i) {
    add(-static_cast<int>(i) - 1, scene.blobs[i].x, scene.blobs[i].y, scene.blobs[i].radius);
  }
  cloud.points_lidar.reserve(static_cast<std::size_t>(m.rings * m.columns));
  for (int c = 0; c < m.columns; ++c) {
    const double dt = m.period_s * c / m.columns;
    const Eigen::Isometry3d T_wl = traj(t_start + dt) * ex.T_body_lidar;
    const double az = 2.0 * glio::units::kPi * c / m.columns;
    for (int r = 0; r < m.rings; ++r) {
      const double el =
          (m.vfov_min_deg + (m.vfov_max_deg - m.vfov_min_deg) * r / std::max(1, m.rings - 1)) *
          glio::units::kPi / 180.0;
      const Eigen::Vector3d d_l(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                std::sin(el));
      const Eigen::Vector3d d_w = T_wl.linear() * d_l;
      const double waz = std::atan2(d_w.y(), d_w.x());
      int bucket = static_cast<int>(
          std::floor((waz + glio::units::kPi) / (2 * glio::units::kPi) * kBuckets));
      bucket = std::clamp(bucket, 0, kBuckets - 1);
      double t_hit = 0.0;
      if (!Intersect(scene, buckets[static_cast<std::size_t>(bucket)], T_wl.translation(), d_w,
                     m.max_range_m, &t_hit)) {
        continue;
      }
      cloud.points_lidar.push_back((d_l * t_hit).cast<float>());
      cloud.time_offset_s.push_back(static_cast<float>(dt));
      cloud.ring.push_back(static_cast<std::uint16_t>(r));
    }
  }
  return cloud;
}

// A GNSS fix of the antenna at time t (exact unless noise is given), for an orchard whose truth
// world frame is ENU rotated by `yaw_enu_world` about the geodetic origin.
inline GnssFix GnssAt(const Trajectory& traj,
                      double t,
                      const Extrinsics& ex,
                      double lat0,
                      double lon0,
                      double alt0,
                      double yaw_world_in_enu,
                      GnssStatus status,
                      int sats,
                      const Eigen::Vector3d& offset_enu = Eigen::Vector3d::Zero()) {
  const Eigen::Vector3d p_w = traj(t) * ex.T_body_antenna.translation();
  const Eigen::Vector3d p_enu =
      Eigen::AngleAxisd(yaw_world_in_enu, Eigen::Vector3d::UnitZ()) * p_w + offset_enu;
  GaussKruger gk(lat0, lon0, alt0);
  GnssFix f;
  f.t_s = t;
  gk.Reverse(p_enu, &f.lat_deg, &f.lon_deg, &f.alt_m);
  f.status = status;
  f.num_sats = sats;
  const double s = status == GnssStatus::kFixed ? 0.02 : 0.5;
  f.position_cov_enu_m2 = Eigen::Matrix3d::Identity() * s * s;
  return f;
}

// A smooth (C2) drive: standing still until t_still, then accelerating (smoothstep over 2 s) to
// `speed` along x with a gentle lateral and yaw wave and a little roll; the body 0.7 m above the
// ground.
inline Trajectory DriveTrajectory(double t_still, double speed, double y0, double wave_m) {
  return [=](double t) {
    const double s = std::max(0.0, t - t_still);
    // Position along x: integral of speed * smoothstep(s / 2).
    double x = 0.0;
    if (s < 2.0) {
      const double u = s / 2.0;
      x = speed * 2.0 * (u * u * u - 0.5 * u * u * u * u);
    } else {
      x = speed * (1.0 + (s - 2.0));
    }
    const double y = y0 + wave_m * (1.0 - std::cos(0.3 * x));
    const double dy_dx = wave_m * 0.3 * std::sin(0.3 * x);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = (Eigen::AngleAxisd(std::atan(dy_dx), Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(0.01 * std::sin(0.7 * x), Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
    T.translation() = Eigen::Vector3d(x, y, 0.7);
    return T;
  };
}

// Feeds an Odometry-like object the messages of [0, duration) in time order: IMU at imu_hz, a
// sweep every lidar period (handed over at its end time, as a driver does), GNSS at gnss_hz
// (when `gnss` is set; it returns the fix or nullopt-like status kNone to skip).
template <class Odo, class GnssFn>
void RunSequence(Odo* odo,
                 const Scene& scene,
                 const Trajectory& traj,
                 const Extrinsics& ex,
                 const LidarModel& lidar,
                 double duration,
                 double imu_hz,
                 double gnss_hz,
                 GnssFn gnss,
                 double first_scan_s = 3.05) {
  const double imu_dt = 1.0 / imu_hz;
  const long n_imu = static_cast<long>(duration * imu_hz);
  double next_scan = first_scan_s;
  double next_gnss = gnss_hz > 0.0 ? 0.5 / gnss_hz : 1e300;
  for (long i = 1; i <= n_imu; ++i) {
    const double t = static_cast<double>(i) * imu_dt;
    odo->AddImu(ImuAt(traj, t, ex));
    while (next_gnss <= t) {
      GnssFix f = gnss(next_gnss);
      if (f.status != GnssStatus::kNone || f.num_sats > 0) odo->AddGnss(f);
      next_gnss += 1.0 / gnss_hz;
    }
    if (t >= next_scan + lidar.period_s) {
      odo->AddScan(CastScan(scene, traj, ex, lidar, next_scan));
      next_scan += lidar.period_s;
    }
  }
}

}  // namespace fusion::testing
