// A scenario: every module's configuration, as read from scenarios/*.yaml (+ --set, --seed).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "fusion/config.h"
#include "harness/fault_config.h"
#include "sim/sim_config.h"
#include "worlds/world_config.h"

namespace harness {

// Thresholds a scenario sets for the runs of one fusion mode (scenario keys expect.<mode>.*).
struct Expect {
  double ate_trans_rmse_m_max = -1.0;  // < 0: not checked
  double ate_rot_rmse_deg_max = -1.0;
  int row_switches_max = -1;
  double recovery_s_max = -1.0;
  double outage_max_error_m_max = -1.0;
};

// expect.glio, expect.lio, expect.lo: each mode has its own thresholds.
struct ExpectByMode {
  Expect glio;
  Expect lio;
  Expect lo;
  Expect gnss;

  // The thresholds of `mode` ("glio" | "lio" | "lo" | "gnss"; anything else gets glio's).
  const Expect& For(const std::string& mode) const {
    if (mode == "lio") return lio;
    if (mode == "lo") return lo;
    if (mode == "gnss") return gnss;
    return glio;
  }
};

struct Scenario {
  std::string name = "quick";
  std::string source = "<embedded quick.yaml>";  // file the scenario came from
  std::uint64_t seed = 1;
  double duration_s = 30.0;
  worlds::WorldConfig world;
  worlds::RouteConfig route;  // robot.route, robot.start_row, robot.speed_mps, ...
  sim::RobotConfig robot;
  sim::LidarConfig lidar;
  sim::ImuConfig imu;
  sim::GnssConfig gnss;
  sim::WindConfig wind;
  fusion::Config fusion;
  std::vector<FaultConfig> faults;  // injected between the simulator and the cores (faults.h)
  std::vector<std::string> modes = {"glio"};  // run.modes: fusion modes run on the same data
  ExpectByMode expect;
};

template <class V>
void VisitFields(Expect& c, V& v) {
  v.Value("ate_trans_rmse_m_max", &c.ate_trans_rmse_m_max, -1.0, 1.0e4);
  v.Value("ate_rot_rmse_deg_max", &c.ate_rot_rmse_deg_max, -1.0, 360.0);
  v.Value("row_switches_max", &c.row_switches_max, -1, 100000);
  v.Value("recovery_s_max", &c.recovery_s_max, -1.0, 1.0e5);
  v.Value("outage_max_error_m_max", &c.outage_max_error_m_max, -1.0, 1.0e4);
}

// The scenario's keys (protocol: worlds/world_config.h). The top level uses two more visitor
// calls that only the harness visitors (harness/scenario_visitors.h) know:
//   v.Text(name, &string)                       free text
//   v.ChoiceList(name, &vector<string>, {...})  list of names from a fixed set
template <class V>
void VisitFields(Scenario& s, V& v) {
  v.Text("name", &s.name);
  v.Value("seed", &s.seed, std::uint64_t{0}, UINT64_MAX);
  v.Value("duration_s", &s.duration_s, 1.0, 36000.0);
  v.Section("world", [&] { VisitFields(s.world, v); });
  v.Section("robot", [&] {
    VisitFields(s.route, v);
    VisitFields(s.robot, v);
  });
  v.Section("lidar", [&] { VisitFields(s.lidar, v); });
  v.Section("imu", [&] { VisitFields(s.imu, v); });
  v.Section("gnss", [&] { VisitFields(s.gnss, v); });
  v.Section("wind", [&] { VisitFields(s.wind, v); });
  v.Section("fusion", [&] { VisitFields(s.fusion, v); });
  v.List("faults", &s.faults, [&](FaultConfig& f) { VisitFields(f, v); });
  v.Section("run", [&] { v.ChoiceList("modes", &s.modes, {"glio", "lio", "lo", "gnss"}); });
  v.Section("expect", [&] {
    v.Section("glio", [&] { VisitFields(s.expect.glio, v); });
    v.Section("lio", [&] { VisitFields(s.expect.lio, v); });
    v.Section("lo", [&] { VisitFields(s.expect.lo, v); });
    v.Section("gnss", [&] { VisitFields(s.expect.gnss, v); });
  });
}

}  // namespace harness
