// Tests reports/tum_io, report_json (and its schema, report_schema.h) and csv_io: round trips,
// byte-stable output, and bad input naming file:line (TUM) or the key path (report.json).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/input_error.h"
#include "reports/csv_io.h"
#include "reports/report_json.h"
#include "reports/tum_io.h"

namespace reports {
namespace {

std::string TempPath(const std::string& name) {
  return std::string(GLIO_BINARY_DIR) + "/report_io_test_" + name;
}

void WriteText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST(TumIo, ParsesSkipsCommentsAndNormalises) {
  const Trajectory t = ParseTum("# header\n\n1.0 1 2 3 0 0 0 2\n2.5\t4 5 6 0 0 1 1\r\n", "x.tum");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_DOUBLE_EQ(t.t_s[1], 2.5);
  EXPECT_DOUBLE_EQ(t.position_m[1].y(), 5.0);
  EXPECT_NEAR(t.rotation[0].w(), 1.0, 1e-15);
  EXPECT_NEAR(t.rotation[1].norm(), 1.0, 1e-15);
  EXPECT_NEAR(t.rotation[1].z(), std::sqrt(0.5), 1e-15);
}

TEST(TumIo, MalformedLinesNameFileAndLine) {
  const auto message = [](const std::string& text) {
    try {
      ParseTum(text, "est.tum");
    } catch (const glio::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("0 0 0 0 0 0 0 1\n0 0 0 0 0 0 1\n").rfind("est.tum:2:", 0), 0u);
  EXPECT_NE(message("# c\n0 0 0 abc 0 0 0 1\n").find("est.tum:2: column 4"), std::string::npos);
  EXPECT_NE(message("0 0 0 0 0 0 0 0\n").find("est.tum:1: quaternion"), std::string::npos);
  EXPECT_NE(message("0 0 0 nan 0 0 0 1\n").find("est.tum:1:"), std::string::npos);
  EXPECT_THROW(ReadTum(TempPath("missing.tum")), glio::InputError);
}

TEST(TumIo, WriteReadRoundTrip) {
  Trajectory t;
  t.Push(1.25, Eigen::Vector3d(1.5, -2.25, 0.125),
         Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ())));
  const std::string path = TempPath("rt.tum");
  WriteTum(path, t);
  const Trajectory back = ReadTum(path);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_NEAR((back.position_m[0] - t.position_m[0]).norm(), 0.0, 1e-9);
  EXPECT_NEAR(back.rotation[0].angularDistance(t.rotation[0]), 0.0, 1e-11);
  EXPECT_EQ(FormatTum(back), FormatTum(t));
}

RunReport Sample() {
  RunReport r;
  r.scenario = "quick";
  r.seed = 7;
  r.git = "abc123";
  ModeReport m;
  m.ate.trans_m = Stats{0.1, 0.09, 0.08, 0.02, 0.01, 0.3, 100};
  m.rpe.unit = "m";
  m.kitti.t_err_pct = 1.5;
  m.row_switches.count = 1;
  m.row_switches.events.push_back(RowSwitchEvent{3.0, 4.0, 1, 2, true});
  OutageScore o;
  o.start_s = 10.0;
  o.duration_s = 60.0;
  m.gnss_outages.push_back(o);  // never recovered: recovery_s null
  m.gnss.float_ = 3;
  m.faults.json()["lidar_dropouts"] = 2;
  r.runs.emplace_back("lo", m);
  r.runs.emplace_back("glio", m);
  r.expect.json()["glio"]["ate_trans_rmse_m_max"] = 0.05;
  r.passed = false;
  return r;
}

TEST(ReportJson, SchemaKeysOrderAndRoundTrip) {
  const RunReport r = Sample();
  const std::string text = FormatRunReport(r);
  // Schema keys in the documented order; modes keep their order; null for no recovery.
  EXPECT_LT(text.find("\"schema\": \"glio.report/1\""), text.find("\"scenario\""));
  EXPECT_LT(text.find("\"lo\""), text.find("\"glio\""));
  EXPECT_NE(text.find("\"recovery_s\": null"), std::string::npos);
  EXPECT_NE(text.find("\"float\": 3"), std::string::npos);
  EXPECT_NE(text.find("\"r_err_deg_per_100m\": null"), std::string::npos);
  for (const char* key : {"\"ate\"", "\"rpe\"", "\"kitti\"", "\"drift_pct_per_100m\"",
                          "\"row_switches\"", "\"gnss_outages\"", "\"gnss\"", "\"timing\"",
                          "\"scan_ms\"", "\"realtime_factor\"", "\"faults\"", "\"passed\""}) {
    EXPECT_NE(text.find(key), std::string::npos) << key;
  }
  const std::string path = TempPath("report.json");
  WriteRunReport(path, r);
  const RunReport back = ReadRunReport(path);
  EXPECT_EQ(FormatRunReport(back), text);  // byte-identical after a round trip
  ASSERT_EQ(back.runs.size(), 2u);
  EXPECT_EQ(back.runs[0].first, "lo");
  EXPECT_FALSE(back.Find("glio")->gnss_outages[0].recovery_s.has_value());
  EXPECT_EQ(back.Find("glio")->ate.trans_m.n, 100);
}

TEST(ReportJson, BadReportsNameTheKey) {
  const std::string path = TempPath("bad.json");
  WriteText(path, "{\"schema\": \"glio.report/1\", \"scenario\": 3}");
  try {
    ReadRunReport(path);
    FAIL() << "no error";
  } catch (const glio::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'scenario'"), std::string::npos) << e.what();
  }
  WriteText(path, "{not json");
  EXPECT_THROW(ReadRunReport(path), glio::InputError);
  WriteText(path, "{\"schema\": \"other/2\"}");
  EXPECT_THROW(ReadRunReport(path), glio::InputError);
}

// A report with a value other than the default in every key the schema declares.
RunReport FullSample() {
  RunReport r = Sample();
  ModeReport& m = r.runs[1].second;
  m.headline = "anchored";
  m.ate_anchored.rot_deg = Stats{1.5, 1.25, 1.0, 0.5, 0.25, 3.0, 9};
  m.ate_gnss_frame = AteBlock{};
  m.ate_gnss_frame->trans_m = Stats{0.07, 0.06, 0.05, 0.02, 0.01, 0.15, 600};
  m.align = "sim3";
  m.alignment = AlignmentBlock{{4.0, 2.0, 0.5}, 0.7, true, "ill conditioned"};
  m.rpe = RpeBlock{Stats{0.2, 0.1, 0.1, 0.05, 0.0, 0.4, 50}, Stats{}, 10.0, "f"};
  m.rpe_segments.push_back(RpeSegment{10.0, 12, 0.01, 0.02, 0.03, 0.04, 0.05});
  m.kitti = KittiBlock{2.5, 0.75, 4};
  m.drift_pct_per_100m = 1.25;
  m.row_switches.headland_count = 1;
  m.row_switches.row_correct_fraction = 0.875;
  m.row_switches.lateral_err_m.max = 0.625;
  OutageScore& o = m.gnss_outages[0];
  o.max_error_m = 1.5;
  o.error_at_end_m = 1.25;
  o.recovery_s = 2.5;
  o.cause = "canopy";
  o.pre_rmse_m = 0.125;
  o.recovery_threshold_m = 0.25;
  o.return_status = "fixed";
  o.recovery_scored = false;
  m.gnss = GnssCounts{100, 60, 20, 10, 10, 80, 5};
  m.timing = TimingBlock{12.5, 20.0, 30.0, 5.0, 60.0, 12.0};
  m.memory = MemoryBlock{3.5, 3.25, 10.5, 42};
  m.matched_poses = 600;
  m.passed = false;
  m.failure = "diverged";
  r.seed = 18446744073709551615u;  // the largest seed
  return r;
}

TEST(ReportJson, WrittenThenReadBackGivesTheSameStructure) {
  const RunReport r = FullSample();
  const RunReport back = RunReportFromJson(ToJson(r), "full.json");
  EXPECT_EQ(ToJson(back), ToJson(r));
  EXPECT_EQ(back.seed, r.seed);
  ASSERT_NE(back.Find("glio"), nullptr);
  const ModeReport& m = *back.Find("glio");
  EXPECT_EQ(m.headline, "anchored");
  EXPECT_EQ(m.ate_anchored.rot_deg.n, 9);
  ASSERT_TRUE(m.ate_gnss_frame.has_value());
  EXPECT_EQ(m.ate_gnss_frame->trans_m.max, 0.15);
  EXPECT_EQ(m.alignment.singular_values, (std::vector<double>{4.0, 2.0, 0.5}));
  EXPECT_TRUE(m.alignment.ill_conditioned);
  EXPECT_EQ(m.rpe.unit, "f");
  ASSERT_EQ(m.rpe_segments.size(), 1u);
  EXPECT_EQ(m.rpe_segments[0].q3, 0.04);
  EXPECT_EQ(m.kitti.r_err_deg_per_100m.value_or(-1.0), 0.75);
  EXPECT_EQ(m.gnss_outages[0].recovery_s.value_or(-1.0), 2.5);
  EXPECT_EQ(m.gnss_outages[0].return_status, "fixed");
  EXPECT_FALSE(m.gnss_outages[0].recovery_scored);
  EXPECT_EQ(m.gnss.float_, 20);
  EXPECT_EQ(m.timing.scan_ms_p95, 20.0);
  EXPECT_EQ(m.memory.keyframes, 42);
  EXPECT_EQ(m.matched_poses, 600);
  EXPECT_EQ(m.failure, "diverged");
  EXPECT_EQ(back.Find("lo")->failure, "");  // an empty failure is not written
  // The GNSS-frame ATE only where a core had one: absent, not written, read back absent.
  EXPECT_FALSE(back.Find("lo")->ate_gnss_frame.has_value());
  EXPECT_FALSE(ToJson(r)["runs"]["lo"].contains("ate_gnss_frame"));
  EXPECT_EQ(back.expect.json(), r.expect.json());
}

TEST(ReportJson, NonFiniteNumbersAreWrittenNullAndReadBackAsNaN) {
  RunReport r = Sample();
  r.runs[0].second.drift_pct_per_100m = std::numeric_limits<double>::infinity();
  const nlohmann::ordered_json j = ToJson(r);
  EXPECT_TRUE(j["runs"]["lo"]["drift_pct_per_100m"].is_null());
  EXPECT_TRUE(std::isnan(RunReportFromJson(j, "x.json").runs[0].second.drift_pct_per_100m));
}

TEST(ReportJson, WrongTypedKeysAreRefusedNamingTheKey) {
  const auto message = [](const std::vector<std::string>& path, nlohmann::ordered_json value) {
    nlohmann::ordered_json j = ToJson(FullSample());
    nlohmann::ordered_json* at = &j;
    for (const std::string& key : path) at = &(*at)[key];
    *at = std::move(value);
    try {
      RunReportFromJson(j, "runs/a/report.json");
    } catch (const glio::InputError& e) {
      EXPECT_EQ(e.exit_code(), 2);
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message({"runs", "glio", "rpe", "delta"}, "ten"),
            "runs/a/report.json: key 'runs.glio.rpe.delta': expected a number");
  EXPECT_EQ(message({"runs", "glio", "gnss", "epochs"}, 1.5),
            "runs/a/report.json: key 'runs.glio.gnss.epochs': expected an integer");
  EXPECT_EQ(message({"runs", "lo", "passed"}, "yes"),
            "runs/a/report.json: key 'runs.lo.passed': expected true or false");
  EXPECT_EQ(message({"runs", "glio", "timing", "scan_ms", "p95"}, nlohmann::ordered_json::array()),
            "runs/a/report.json: key 'runs.glio.timing.scan_ms.p95': expected a number");
  EXPECT_EQ(message({"runs", "glio", "kitti", "t_err_pct"}, true),
            "runs/a/report.json: key 'runs.glio.kitti.t_err_pct': expected a number or null");
  EXPECT_EQ(message({"runs", "glio", "gnss_outages"}, 3),
            "runs/a/report.json: key 'runs.glio.gnss_outages': expected a list");
  EXPECT_EQ(message({"seed"}, "7"), "runs/a/report.json: key 'seed': expected an integer");
  EXPECT_EQ(message({"runs"}, nlohmann::ordered_json::array()),
            "runs/a/report.json: key 'runs': expected a map of mode to report");
  EXPECT_EQ(message({"schema"}, "glio.report/2"),
            "runs/a/report.json: key 'schema': expected \"glio.report/1\", got \"glio.report/2\"");
}

TEST(ReportJson, KeysOfLaterVersionsMayBeMissingTogether) {
  nlohmann::ordered_json j = ToJson(FullSample());
  nlohmann::ordered_json& mode = j["runs"]["glio"];
  // A report from before the anchored ATE: align, headline and alignment came with it.
  for (const char* key : {"ate_anchored", "align", "headline", "alignment", "rpe_segments",
                          "memory", "matched_poses", "passed", "failure"}) {
    mode.erase(key);
  }
  mode["gnss_outages"][0].erase("return_status");
  mode["gnss_outages"][0].erase("recovery_scored");
  const ModeReport m = RunReportFromJson(j, "old.json").runs[1].second;
  EXPECT_EQ(m.headline, "aligned");
  EXPECT_EQ(m.align, "se3");
  EXPECT_TRUE(m.rpe_segments.empty());
  EXPECT_EQ(m.memory.keyframes, 0);
  EXPECT_TRUE(m.passed);
  EXPECT_EQ(m.gnss_outages[0].return_status, "none");
  // With the key they came with, the others are required.
  j = ToJson(FullSample());
  j["runs"]["glio"].erase("alignment");
  EXPECT_THROW(RunReportFromJson(j, "x.json"), glio::InputError);
  j = ToJson(FullSample());
  j["runs"]["glio"]["gnss_outages"][0].erase("recovery_scored");
  try {
    RunReportFromJson(j, "x.json");
    FAIL() << "no error";
  } catch (const glio::InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "x.json: key 'runs.glio.gnss_outages[].recovery_scored': expected a value (key is "
              "missing)");
  }
}

TEST(CsvIo, ErrorsAndGnssRoundTrip) {
  std::vector<ErrorRow> rows = {{"glio", 0.1, 0.02, 0.5, -0.01, "fixed", 14, 2, 2},
                                {"lio", 0.2, 0.5, 1.0, 0.3, "none", 0, -1, -1}};
  const std::string path = TempPath("errors.csv");
  WriteErrorsCsv(path, rows);
  const std::vector<ErrorRow> back = ReadErrorsCsv(path);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].mode, "lio");
  EXPECT_EQ(back[0].clear_sats, 14);
  EXPECT_EQ(back[1].true_lane, -1);
  EXPECT_NEAR(back[0].lateral_err_m, -0.01, 1e-12);
  EXPECT_EQ(FormatErrorsCsv(back), FormatErrorsCsv(rows));

  const std::vector<GnssPoint> fixes = {{1.0, {1, 2, 3}, "float", 1},
                                        {1.1, {1, 2, 3}, "single", -1}};
  const std::string gpath = TempPath("gnss_fixes.csv");
  WriteGnssCsv(gpath, fixes);
  const auto gback = ReadGnssCsv(gpath);
  ASSERT_EQ(gback.size(), 2u);
  EXPECT_EQ(gback[0].accepted, 1);
  EXPECT_EQ(gback[1].accepted, -1);
  EXPECT_EQ(gback[1].state, "single");

  WriteText(path,
            "mode,t,trans_err_m,rot_err_deg,lateral_err_m,gnss_state,clear_sats,true_lane,"
            "est_lane\nglio,x,0,0,0,fixed,1,1,1\n");
  try {
    ReadErrorsCsv(path);
    FAIL() << "no error";
  } catch (const glio::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("errors.csv:2:"), std::string::npos) << e.what();
  }
  // An integer column beyond int: rejected at its line (the cast was undefined; fuzz_csv).
  WriteText(path,
            "mode,t,trans_err_m,rot_err_deg,lateral_err_m,gnss_state,clear_sats,true_lane,"
            "est_lane\nglio,0,0,0,0,fixed,1e51,1,1\n");
  try {
    ReadErrorsCsv(path);
    FAIL() << "no error";
  } catch (const glio::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("errors.csv:2: column 'clear_sats'"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace reports
