// Hierarchical nonlinear geometric observer of the GLIO core (sec. 2.5, Eq. 13, from DLIO).
#pragma once

#include <Eigen/Geometry>

#include "fusion/imu.h"

namespace fusion {

// Gains of Eq. (13), DLIO defaults geo/Kq, Kgb, Kp, Kv, Kab, and the bias bounds.
struct ObserverGains {
  double gamma1 = 4.0;               // attitude
  double gamma2 = 1.0;               // gyro bias
  double gamma3 = 4.5;               // position
  double gamma4 = 11.25;             // velocity
  double gamma5 = 2.25;              // accelerometer bias
  double accel_bias_max_mps2 = 5.0;  // DLIO geo/abias_max
  double gyro_bias_max_radps = 0.5;  // DLIO geo/gbias_max
};

// The estimated state X = [p, q, v, b_a, b_w] (T_W_G is kept by the GNSS alignment).
struct ObserverState {
  NavState nav;
  Eigen::Vector3d accel_bias_mps2 = Eigen::Vector3d::Zero();  // body frame
  Eigen::Vector3d gyro_bias_radps = Eigen::Vector3d::Zero();  // body frame
};

// Eq. (13), with q_e = q_hat^* (x) q_meas = (q_e0, q_e) and p_e = p_meas - p_hat:
//   q_hat <- q_hat + dt+ gamma1 q_hat (x) [1 - |q_e0|, sgn(q_e0) q_e]
//   b_w   <- b_w   - dt+ gamma2 q_e0 q_e
//   p_hat <- p_hat + dt+ gamma3 p_e
//   v_hat <- v_hat + dt+ gamma4 p_e
//   b_a   <- b_a   - dt+ gamma5 R(q_hat)^T p_e
// The attitude branch (first two) never reads p_e: the hierarchy of the paper. Each gain
// product dt+ gamma is capped at 1 so a long dt+ (e.g. after a dropped scan) cannot overshoot.
void ObserverUpdate(const ObserverGains& gains,
                    const Eigen::Isometry3d& T_world_body_measured,
                    double dt_plus_s,
                    ObserverState* state);

}  // namespace fusion
