// The accelerometer as an inclinometer of the odometry frame, the reference of the GNSS filter's
// levelling update (fusion/gnss_filter.h, UpdateLevel; beyond the paper).
#pragma once

#include <Eigen/Core>

namespace fusion {

// What a window of IMU samples says of the odometry frame's tilt. Over [t0, t1] the specific
// force f (the accelerometer, calibration bias removed) rotated by the odometry's attitude R_O
// integrates to the velocity change less gravity: int R f dt = v(t1) - v(t0) + g e_z T. If O is
// tilted by a small e against the level, R_O = (I - [e]x) R and the odometry's velocities are
// tilted alike, so the residual (int R_O f dt - (v_O(t1) - v_O(t0))) / T = (I - [e]x) g e_z,
// whose horizontal part is g (-e_y, e_x): exact for any motion in the window, turns included,
// because the tilt of the velocities cancels. A horizontal accelerometer bias b (body x, y,
// constant) adds R_O b: z = (-e_y, e_x) + Rbar_xy b / g with Rbar the window's mean attitude.
struct LevelSample {
  Eigen::Vector2d z = Eigen::Vector2d::Zero();             // rad
  double r = 0.0;                                          // per-axis variance of z, rad^2
  Eigen::Matrix3d R_mean = Eigen::Matrix3d::Identity();    // mean odometry attitude
  double duration_s = 0.0;
};

class LevelWindow {
 public:
  // Starts a window at t_s with the odometry's velocity there (a fault restarts it).
  void Start(double t_s, const Eigen::Vector3d& v_odom_mps);
  bool started() const { return started_; }
  void Stop() { started_ = false; }
  // One IMU sample interval of dt_s ending at a sample: the odometry's attitude then and the body
  // specific force (lever arm and the calibration's bias removed).
  void Add(double dt_s, const Eigen::Matrix3d& R_odom_body, const Eigen::Vector3d& f_body_mps2);
  // At a sweep end t_s with the odometry's velocity there: once the window spans window_s, its
  // sample (noise: the accelerometer's white noise density over T and the velocity error
  // velocity_sigma_mps at each end, over g), and a new window from here. False before.
  bool Finish(double t_s,
              const Eigen::Vector3d& v_odom_mps,
              double window_s,
              double gravity_mps2,
              double accel_noise_density_mps2_rthz,
              double velocity_sigma_mps,
              LevelSample* sample);

 private:
  bool started_ = false;
  double t0_s_ = 0.0;
  double integrated_s_ = 0.0;
  Eigen::Vector3d v0_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d force_sum_ = Eigen::Vector3d::Zero();  // int R_O f dt
  Eigen::Matrix3d R_sum_ = Eigen::Matrix3d::Zero();      // int R_O dt
};

}  // namespace fusion
