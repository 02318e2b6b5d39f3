// Tests `glio run --external` and `glio score` as processes: the example estimator is scored
// beside the built-in mode; estimators that fail, hang past their limit or write garbage are
// failed modes with their reason (the others scored, exit 1); glio score adds a TUM file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/app/glio_process.h"

namespace {

namespace fs = std::filesystem;
using app_test::RunGlio;
using app_test::ScratchDir;

const char* kTinyNoScene =
    " --set duration_s=5 --set world.rows=2 --set world.row_length_m=10 --no-scene --quiet";

nlohmann::json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

TEST(ExternalCli, ExampleScoredAndBadEstimatorsFailWithTheirReason) {
  const fs::path dir = ScratchDir("external_run");
  const std::string script =
      std::string(GLIO_SOURCE_DIR) + "/scripts/estimators/gnss_dead_reckoning.py";
  const auto r = RunGlio("run scenarios/quick.yaml --mode glio --out '" + dir.string() + "'" +
                         kTinyNoScene + " --external 'dr=" + script +
                         " {dataset} {out}' --external 'fails=exit 3 # {out}' --external "
                         "'hangs=sleep 20 # {out}' --external-time-limit 1.5 --external "
                         "'garbage=echo 1 2 3 > {out}'");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("FAILED fails: exited with code 3"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("FAILED hangs: killed after its time limit of 1.5 s"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("FAILED garbage: wrote an invalid TUM file"), std::string::npos)
      << r.output;
  const nlohmann::json report = ReadJson(dir / "report.json");
  EXPECT_FALSE(report["passed"].get<bool>());
  EXPECT_TRUE(report["runs"]["glio"]["passed"].get<bool>());
  const nlohmann::json& dr = report["runs"]["dr"];
  EXPECT_TRUE(dr["passed"].get<bool>());
  EXPECT_EQ(dr["headline"], "anchored");
  EXPECT_GT(dr["matched_poses"].get<int>(), 20);
  // GNSS dead reckoning stays within metres of the truth, but is no odometry: not centimetres.
  const double ate = dr["ate_anchored"]["trans"]["rmse"].get<double>();
  EXPECT_GT(ate, 0.0);
  EXPECT_LT(ate, 5.0);
  for (const char* name : {"fails", "hangs", "garbage"}) {
    EXPECT_FALSE(report["runs"][name]["passed"].get<bool>()) << name;
    EXPECT_FALSE(report["runs"][name]["failure"].get<std::string>().empty()) << name;
    EXPECT_TRUE(fs::exists(dir / "external" / name / "output.log")) << name;
    EXPECT_TRUE(fs::exists(dir / "external" / name / "result.json")) << name;
  }
  EXPECT_TRUE(ReadJson(dir / "external" / "hangs" / "result.json")["timed_out"].get<bool>());
  EXPECT_EQ(ReadJson(dir / "external" / "fails" / "result.json")["exit_code"], 3);
  EXPECT_TRUE(fs::exists(dir / "est_dr.tum"));
  EXPECT_TRUE(fs::exists(dir / "est_glio.tum"));
  EXPECT_TRUE(fs::exists(dir / "external" / "dataset" / "gnss.csv"));

  const auto bad =
      RunGlio("run scenarios/quick.yaml --external 'x y=cmd {out}'" + std::string(kTinyNoScene));
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  const auto no_out =
      RunGlio("run scenarios/quick.yaml --external 'x=cmd'" + std::string(kTinyNoScene));
  EXPECT_EQ(no_out.exit_code, 2) << no_out.output;
  EXPECT_NE(no_out.output.find("must name {out}"), std::string::npos) << no_out.output;
}

TEST(ExternalCli, ScoreAddsAnEstimateToARunFolder) {
  const fs::path dir = ScratchDir("score_run");
  ASSERT_EQ(
      RunGlio("run scenarios/quick.yaml --mode glio --out '" + dir.string() + "'" + kTinyNoScene)
          .exit_code,
      0);
  // The truth itself, shifted by 1 m in x: anchored on the truth it is exact.
  const fs::path shifted = dir.parent_path() / "score_run_shifted.tum";
  {
    std::ifstream gt(dir / "gt.tum");
    std::ofstream out(shifted);
    double t, x, y, z, qx, qy, qz, qw;
    std::string line;
    while (std::getline(gt, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream in(line);
      in >> t >> x >> y >> z >> qx >> qy >> qz >> qw;
      out << t << ' ' << x + 1.0 << ' ' << y << ' ' << z << ' ' << qx << ' ' << qy << ' ' << qz
          << ' ' << qw << '\n';
    }
  }
  const auto r = RunGlio("score '" + dir.string() + "' truthy='" + shifted.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json report = ReadJson(dir / "report.json");
  EXPECT_LT(report["runs"]["truthy"]["ate_anchored"]["trans"]["rmse"].get<double>(), 1e-3);
  EXPECT_TRUE(fs::exists(dir / "est_truthy.tum"));
  EXPECT_TRUE(fs::exists(dir / "est_glio.tum"));  // est.tum renamed: two modes now
  EXPECT_FALSE(fs::exists(dir / "est.tum"));
  std::ifstream html(dir / "index.html");
  const std::string page((std::istreambuf_iterator<char>(html)), std::istreambuf_iterator<char>());
  EXPECT_NE(page.find("truthy"), std::string::npos);

  EXPECT_EQ(RunGlio("score '" + dir.string() + "' bad").exit_code, 2);
  EXPECT_EQ(RunGlio("score '" + dir.string() + "' x=/nonexistent.tum").exit_code, 2);
  EXPECT_EQ(RunGlio("score /nonexistent_dir x=" + shifted.string()).exit_code, 2);
}

}  // namespace
