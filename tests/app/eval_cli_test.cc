// Tests `glio eval` as a process: the table and JSON of a known case, and bad input (malformed
// TUM line, missing file, bad option values, no matching stamps) giving exit 2 with file:line.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace {

struct Result {
  int code = -1;
  std::string output;  // stdout and stderr
};

Result RunEval(const std::string& args) {
  const std::string cmd = std::string(GLIO_BINARY_DIR) + "/glio eval " + args + " 2>&1";
  Result r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return r;
  char buffer[4096];
  while (fgets(buffer, sizeof buffer, pipe) != nullptr) r.output += buffer;
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string Tmp(const std::string& name) {
  return std::string(GLIO_BINARY_DIR) + "/eval_cli_test_" + name;
}

// gt: 201 poses along a curve; est: the same shifted by (3, 4, 0) plus a 0.1 m wiggle in z on
// every other pose, so se3 ATE is nonzero and alignment 'none' gives ~5 m.
void WriteFiles() {
  std::ofstream gt(Tmp("gt.tum")), est(Tmp("est.tum"));
  gt << "# t x y z qx qy qz qw\n";
  for (int i = 0; i <= 200; ++i) {
    const double t = 0.1 * i;
    const double x = t;
    const double y = std::sin(0.3 * t);
    gt << t << ' ' << x << ' ' << y << " 0 0 0 0 1\n";
    est << t + 0.002 << ' ' << x + 3 << ' ' << y + 4 << ' ' << (i % 2 ? 0.1 : 0.0) << " 0 0 0 -1\n";
  }
}

TEST(EvalCli, TableAndJsonOfAKnownCase) {
  WriteFiles();
  const Result r = RunEval(Tmp("gt.tum") + " " + Tmp("est.tum") + " --align se3 --rpe-delta 1 " +
                           "--rpe-unit m --json " + Tmp("out.json"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("evo_ape tum " + Tmp("gt.tum") + " " + Tmp("est.tum") + " -a\n"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("evo_rpe tum " + Tmp("gt.tum") + " " + Tmp("est.tum") +
                          " --delta 1 --delta_unit m -a --pose_relation angle_deg"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("ATE trans [m]"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("KITTI"), std::string::npos);
  std::ifstream in(Tmp("out.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["schema"], "glio.report/1");
  EXPECT_EQ(j["ate"]["trans"]["n"], 201);
  // The z wiggle of 0 / 0.1 m alternates: after alignment every pose errs by ~0.05 m.
  EXPECT_NEAR(j["ate"]["trans"]["rmse"].get<double>(), 0.05, 2e-3);
  EXPECT_LT(j["ate"]["rot_deg"]["max"].get<double>(), 0.05);  // se3 tilts to fit the z wiggle
  EXPECT_EQ(j["rpe"]["unit"], "m");
  EXPECT_TRUE(j["kitti"]["t_err_pct"].is_null());  // 20 m path: no 100 m segment

  // No options: evo's defaults (evo_ape aligns nothing, evo_rpe pairs consecutive frames).
  const Result none = RunEval(Tmp("gt.tum") + " " + Tmp("est.tum") + " --json " + Tmp("none.json"));
  ASSERT_EQ(none.code, 0) << none.output;
  EXPECT_NE(none.output.find("  evo_ape tum " + Tmp("gt.tum") + " " + Tmp("est.tum") + "\n"),
            std::string::npos)
      << none.output;
  EXPECT_NE(none.output.find("  evo_rpe tum " + Tmp("gt.tum") + " " + Tmp("est.tum") + "\n"),
            std::string::npos)
      << none.output;
  std::ifstream in2(Tmp("none.json"));
  const nlohmann::json jn = nlohmann::json::parse(in2);
  EXPECT_EQ(jn["align"], "none");
  EXPECT_EQ(jn["rpe"]["unit"], "f");
  EXPECT_EQ(jn["rpe"]["delta"], 1.0);
  EXPECT_EQ(jn["rpe"]["trans"]["n"], 200);  // 201 poses: 200 consecutive pairs
  EXPECT_NEAR(jn["ate"]["trans"]["median"].get<double>(), 5.0, 2e-3);
  EXPECT_NEAR(jn["ate"]["rot_deg"]["max"].get<double>(), 0.0, 1e-9);  // q and -q agree
}

TEST(EvalCli, BadInputExitsTwoNamingFileAndLine) {
  WriteFiles();
  {
    std::ofstream bad(Tmp("bad.tum"));
    bad << "# header\n0 0 0 0 0 0 0 1\n1 0 0 oops 0 0 0 1\n";
  }
  Result r = RunEval(Tmp("gt.tum") + " " + Tmp("bad.tum"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("bad.tum:3:"), std::string::npos) << r.output;

  r = RunEval(Tmp("gt.tum") + " " + Tmp("missing.tum"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("missing.tum"), std::string::npos) << r.output;

  r = RunEval(Tmp("gt.tum") + " " + Tmp("est.tum") + " --align sim4");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--align"), std::string::npos) << r.output;

  r = RunEval(Tmp("gt.tum") + " " + Tmp("est.tum") + " --rpe-unit x");
  EXPECT_EQ(r.code, 2);

  r = RunEval(Tmp("gt.tum") + " " + Tmp("est.tum") + " --max-diff 0.0001");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("match"), std::string::npos) << r.output;
}

}  // namespace
