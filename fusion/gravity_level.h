// The accelerometer as an inclinometer of the odometry frame, the reference of the GNSS filter's
// levelling update (fusion/gnss_filter.h, UpdateLevel; beyond the paper).
#pragma once

#include <Eigen/Core>

namespace fusion {

// What a window of IMU samples says of the odometry frame's tilt. Over [t0, t1], split at a sweep
// end tm (h1 = tm - t0, h2 = t1 - tm), the odometry's positions at the three times give the
// divided second difference (p1 - pm) / h2 - (pm - p0) / h1 = int K a dt, K the tent that rises
// from 0 at t0 to 1 at tm and falls back to 0 at t1 (int K dt = T / 2). The specific force f
// (the accelerometer, calibration bias removed) turned by the odometry's attitude R_O gives
// int K R f dt = int K a dt + g e_z T / 2. If O is tilted by a small e against the level,
// R_O = (I - [e]x) R and the odometry's positions are tilted alike, so the residual
// (int K R_O f dt - the second difference) / (T / 2) = (I - [e]x) g e_z, whose horizontal part is
// g (-e_y, e_x): exact for any motion in the window, turns included, because the tilt of the
// positions cancels. Positions, not velocities: a registration's position is good to millimetres,
// the velocity it implies over a sweep to centimetres per second. A horizontal accelerometer
// bias b (body x, y, constant) adds Rbar b, Rbar the K-weighted mean attitude:
// z = (-e_y, e_x) + Rbar_xy b / g.
struct LevelSample {
  Eigen::Vector2d z = Eigen::Vector2d::Zero();           // rad
  double r = 0.0;                                        // per-axis variance of z, rad^2
  Eigen::Matrix3d R_mean = Eigen::Matrix3d::Identity();  // K-weighted mean odometry attitude
  double duration_s = 0.0;
};

// The window's length and what bounds its error: the accelerometer's white noise density, the
// odometry's position error at each of the three times, and the largest turn over a window.
// In a turn any offset between the positions' time and the IMU's (the observer's lag, a clock
// offset) reads as tilt: the centripetal acceleration turns with the heading, so an offset
// delta leaves about delta times its change over each half in the residual (a U-turn at
// 0.35 m/s^2, delta = 0.1 s, a 5 s window: 3 mrad, faults seed 5).
struct LevelWindowConfig {
  double window_s = 5.0;
  double gravity_mps2 = 9.80665;
  double accel_noise_density_mps2_rthz = 0.0;
  double position_sigma_m = 0.005;
  double max_turn_rad = 0.0;
};

class LevelWindow {
 public:
  // Starts a window at t_s with the odometry's position and heading there (a fault restarts it).
  void Start(double t_s, const Eigen::Vector3d& p_odom_m, double heading_rad);
  bool started() const { return started_; }
  // One IMU sample interval of dt_s ending at t_s: the odometry's attitude then and the body
  // specific force (lever arm and the calibration's bias removed).
  void Add(double t_s,
           double dt_s,
           const Eigen::Matrix3d& R_odom_body,
           const Eigen::Vector3d& f_body_mps2);
  // At a sweep end t_s with the odometry's position and heading there: the first one past
  // window_s / 2 is the window's middle; the first past window_s ends it with its sample
  // (noise: the accelerometer's white noise over int K^2 dt and the position error at each of
  // the three times, over g T / 2) and starts the next window here. A heading more than
  // max_turn_rad from the window's start restarts it. False but at a window's end.
  bool Finish(double t_s,
              const Eigen::Vector3d& p_odom_m,
              double heading_rad,
              const LevelWindowConfig& config,
              LevelSample* sample);

 private:
  // The running integrals from t0 (times relative to t0): int R f, int t R f, int R, int t R.
  struct Integrals {
    Eigen::Vector3d f = Eigen::Vector3d::Zero();
    Eigen::Vector3d tf = Eigen::Vector3d::Zero();
    Eigen::Matrix3d R = Eigen::Matrix3d::Zero();
    Eigen::Matrix3d tR = Eigen::Matrix3d::Zero();
  };
  bool started_ = false;
  bool have_middle_ = false;
  double t0_s_ = 0.0;
  double heading0_rad_ = 0.0;
  double tm_s_ = 0.0;
  Eigen::Vector3d p0_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d pm_ = Eigen::Vector3d::Zero();
  Integrals sum_;
  Integrals at_middle_;
};

}  // namespace fusion
