// The estimator the feeder feeds (feed/feeder.h): any odometry that takes the time-ordered
// sensor messages and gives body poses. fusion::Odometry is one (OdometryEstimator); a C++
// user's own estimator derives from Estimator and runs in the loop beside the built-in modes,
// on the same messages, scored with the same metrics (LoopOptions::in_process,
// RunOptions::in_process).
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fusion/odometry.h"
#include "fusion/types.h"

namespace feed {

class Estimator {
 public:
  virtual ~Estimator() = default;
  // Messages in time order, as a driver publishes them (no look-ahead).
  virtual void AddImu(const fusion::ImuSample& sample) = 0;
  virtual void AddGnss(const fusion::GnssFix& fix) = 0;
  virtual void AddScan(const fusion::PointCloud& cloud) = 0;
  // Called once after the last message: finish buffered work.
  virtual void Flush() {}
  // The estimate: T_world_body in the estimator's own world frame, ascending stamps. It is
  // anchored at its first pose on the truth before scoring.
  virtual std::vector<fusion::StampedPose> Poses() const = 0;
  // The GLIO core behind the estimator, if it is one (its counters go into the report).
  virtual const fusion::Odometry* Core() const { return nullptr; }
  // The core's decision on the last fix given to AddGnss, if the estimator is a GLIO core.
  virtual std::optional<fusion::GnssFixDecision> LastGnssDecision() const { return std::nullopt; }
};

// fusion::Odometry as an Estimator.
class OdometryEstimator : public Estimator {
 public:
  OdometryEstimator(const fusion::Config& config, const fusion::Extrinsics& extrinsics)
      : odometry_(config, extrinsics) {}
  void AddImu(const fusion::ImuSample& sample) override { odometry_.AddImu(sample); }
  void AddGnss(const fusion::GnssFix& fix) override { last_gnss_ = odometry_.AddGnss(fix); }
  void AddScan(const fusion::PointCloud& cloud) override { odometry_.AddScan(cloud); }
  void Flush() override { odometry_.Flush(); }
  std::vector<fusion::StampedPose> Poses() const override { return odometry_.ScanPoses(); }
  const fusion::Odometry* Core() const override { return &odometry_; }
  std::optional<fusion::GnssFixDecision> LastGnssDecision() const override { return last_gnss_; }

 private:
  fusion::Odometry odometry_;
  std::optional<fusion::GnssFixDecision> last_gnss_;
};

// A named in-process estimator: the loop calls `make` once per run.
struct InProcessEstimator {
  std::string name;
  std::function<std::unique_ptr<Estimator>()> make;
};

}  // namespace feed
