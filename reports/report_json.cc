// report.json writer and reader (schema glio.report/1).
#include "reports/report_json.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "reports/tum_io.h"

namespace reports {

using Json = nlohmann::ordered_json;

namespace {

// Non-finite numbers have no JSON form: they are written as null.
Json Num(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }
Json Opt(const std::optional<double>& v) { return v ? Num(*v) : Json(nullptr); }

// Reading helpers: each names `where` and the key path on a missing or mistyped value.
[[noreturn]] void Fail(const std::string& where, const std::string& key, const char* expected) {
  throw FileFormatError(fmt::format("{}: key '{}': expected {}", where, key, expected));
}

const Json& At(const Json& j, const char* key, const std::string& where, const std::string& path) {
  if (!j.is_object() || !j.contains(key)) Fail(where, path + key, "a value (key is missing)");
  return j.at(key);
}

double GetNum(const Json& j, const char* key, const std::string& where, const std::string& path) {
  const Json& v = At(j, key, where, path);
  if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (!v.is_number()) Fail(where, path + key, "a number");
  return v.get<double>();
}

std::optional<double> GetOpt(const Json& j,
                             const char* key,
                             const std::string& where,
                             const std::string& path) {
  const Json& v = At(j, key, where, path);
  if (v.is_null()) return std::nullopt;
  if (!v.is_number()) Fail(where, path + key, "a number or null");
  return v.get<double>();
}

int GetInt(const Json& j, const char* key, const std::string& where, const std::string& path) {
  const Json& v = At(j, key, where, path);
  if (!v.is_number_integer()) Fail(where, path + key, "an integer");
  return v.get<int>();
}

std::string GetStr(const Json& j,
                   const char* key,
                   const std::string& where,
                   const std::string& path) {
  const Json& v = At(j, key, where, path);
  if (!v.is_string()) Fail(where, path + key, "a string");
  return v.get<std::string>();
}

bool GetBool(const Json& j, const char* key, const std::string& where, const std::string& path) {
  const Json& v = At(j, key, where, path);
  if (!v.is_boolean()) Fail(where, path + key, "true or false");
  return v.get<bool>();
}

Stats StatsFromJson(const Json& j, const std::string& where, const std::string& path) {
  Stats s;
  s.rmse = GetNum(j, "rmse", where, path);
  s.mean = GetNum(j, "mean", where, path);
  s.median = GetNum(j, "median", where, path);
  s.std = GetNum(j, "std", where, path);
  s.min = GetNum(j, "min", where, path);
  s.max = GetNum(j, "max", where, path);
  s.n = GetInt(j, "n", where, path);
  return s;
}

AlignmentBlock AlignmentFromJson(const Json& j, const std::string& where, const std::string& p) {
  AlignmentBlock b;
  const Json& d = At(j, "singular_values", where, p);
  if (!d.is_array()) Fail(where, p + "singular_values", "a list of numbers");
  for (const Json& v : d) {
    if (!v.is_number()) Fail(where, p + "singular_values", "a list of numbers");
    b.singular_values.push_back(v.get<double>());
  }
  b.spread_ratio = GetNum(j, "spread_ratio", where, p);
  b.ill_conditioned = GetBool(j, "ill_conditioned", where, p);
  b.warning = GetStr(j, "warning", where, p);
  return b;
}

ModeReport ModeFromJson(const Json& j, const std::string& where, const std::string& p) {
  ModeReport m;
  const Json& ate = At(j, "ate", where, p);
  m.ate.trans_m = StatsFromJson(At(ate, "trans", where, p + "ate."), where, p + "ate.trans.");
  m.ate.rot_deg = StatsFromJson(At(ate, "rot_deg", where, p + "ate."), where, p + "ate.rot_deg.");
  if (j.contains("ate_anchored")) {  // reports before anchored ATE have none
    const Json& an = At(j, "ate_anchored", where, p);
    const std::string ap = p + "ate_anchored.";
    m.ate_anchored.trans_m = StatsFromJson(At(an, "trans", where, ap), where, ap + "trans.");
    m.ate_anchored.rot_deg = StatsFromJson(At(an, "rot_deg", where, ap), where, ap + "rot_deg.");
    m.align = GetStr(j, "align", where, p);
    m.headline = GetStr(j, "headline", where, p);
    m.alignment = AlignmentFromJson(At(j, "alignment", where, p), where, p + "alignment.");
  }
  const Json& rpe = At(j, "rpe", where, p);
  m.rpe.trans_m = StatsFromJson(At(rpe, "trans", where, p + "rpe."), where, p + "rpe.trans.");
  m.rpe.rot_deg = StatsFromJson(At(rpe, "rot_deg", where, p + "rpe."), where, p + "rpe.rot_deg.");
  m.rpe.delta = GetNum(rpe, "delta", where, p + "rpe.");
  m.rpe.unit = GetStr(rpe, "unit", where, p + "rpe.");
  if (j.contains("rpe_segments")) {  // reports before the segment box plots have none
    const Json& list = At(j, "rpe_segments", where, p);
    if (!list.is_array()) Fail(where, p + "rpe_segments", "a list");
    const std::string sp = p + "rpe_segments[].";
    for (const Json& e : list) {
      RpeSegment s;
      s.length_m = GetNum(e, "length_m", where, sp);
      s.n = GetInt(e, "n", where, sp);
      s.min = GetNum(e, "min", where, sp);
      s.q1 = GetNum(e, "q1", where, sp);
      s.median = GetNum(e, "median", where, sp);
      s.q3 = GetNum(e, "q3", where, sp);
      s.max = GetNum(e, "max", where, sp);
      m.rpe_segments.push_back(s);
    }
  }
  const Json& kitti = At(j, "kitti", where, p);
  m.kitti.t_err_pct = GetOpt(kitti, "t_err_pct", where, p + "kitti.");
  m.kitti.r_err_deg_per_100m = GetOpt(kitti, "r_err_deg_per_100m", where, p + "kitti.");
  m.kitti.segments = GetInt(kitti, "segments", where, p + "kitti.");
  m.drift_pct_per_100m = GetNum(j, "drift_pct_per_100m", where, p);

  const Json& rows = At(j, "row_switches", where, p);
  const std::string rp = p + "row_switches.";
  m.row_switches.count = GetInt(rows, "count", where, rp);
  const Json& events = At(rows, "events", where, rp);
  if (!events.is_array()) Fail(where, rp + "events", "a list");
  for (const Json& e : events) {
    RowSwitchEvent ev;
    ev.t_start_s = GetNum(e, "t_start", where, rp + "events[].");
    ev.t_end_s = GetNum(e, "t_end", where, rp + "events[].");
    ev.true_row = GetInt(e, "true_row", where, rp + "events[].");
    ev.est_row = GetInt(e, "est_row", where, rp + "events[].");
    ev.at_headland = GetBool(e, "at_headland", where, rp + "events[].");
    m.row_switches.events.push_back(ev);
  }
  m.row_switches.headland_count = GetInt(rows, "headland_count", where, rp);
  m.row_switches.row_correct_fraction = GetNum(rows, "row_correct_fraction", where, rp);
  m.row_switches.lateral_err_m =
      StatsFromJson(At(rows, "lateral_err_m", where, rp), where, rp + "lateral_err_m.");

  const Json& outages = At(j, "gnss_outages", where, p);
  if (!outages.is_array()) Fail(where, p + "gnss_outages", "a list");
  for (const Json& o : outages) {
    const std::string op = p + "gnss_outages[].";
    OutageScore s;
    s.start_s = GetNum(o, "start_s", where, op);
    s.duration_s = GetNum(o, "duration_s", where, op);
    s.max_error_m = GetNum(o, "max_error_m", where, op);
    s.error_at_end_m = GetNum(o, "error_at_end_m", where, op);
    s.recovery_s = GetOpt(o, "recovery_s", where, op);
    s.cause = GetStr(o, "cause", where, op);
    s.pre_rmse_m = GetNum(o, "pre_rmse_m", where, op);
    s.recovery_threshold_m = GetNum(o, "recovery_threshold_m", where, op);
    if (o.contains("return_status")) {
      s.return_status = GetStr(o, "return_status", where, op);
      s.recovery_scored = GetBool(o, "recovery_scored", where, op);
    }
    m.gnss_outages.push_back(s);
  }

  const Json& g = At(j, "gnss", where, p);
  const std::string gp = p + "gnss.";
  m.gnss.epochs = GetInt(g, "epochs", where, gp);
  m.gnss.fixed = GetInt(g, "fixed", where, gp);
  m.gnss.float_ = GetInt(g, "float", where, gp);
  m.gnss.single = GetInt(g, "single", where, gp);
  m.gnss.none = GetInt(g, "none", where, gp);
  m.gnss.accepted = GetInt(g, "accepted", where, gp);
  m.gnss.rejected = GetInt(g, "rejected", where, gp);

  const Json& t = At(j, "timing", where, p);
  const std::string tp = p + "timing.";
  const Json& scan = At(t, "scan_ms", where, tp);
  m.timing.scan_ms_median = GetNum(scan, "median", where, tp + "scan_ms.");
  m.timing.scan_ms_p95 = GetNum(scan, "p95", where, tp + "scan_ms.");
  m.timing.scan_ms_max = GetNum(scan, "max", where, tp + "scan_ms.");
  m.timing.wall_s = GetNum(t, "wall_s", where, tp);
  m.timing.sim_s = GetNum(t, "sim_s", where, tp);
  m.timing.realtime_factor = GetNum(t, "realtime_factor", where, tp);

  if (j.contains("memory")) {  // reports before the memory block have none
    const Json& mem = At(j, "memory", where, p);
    const std::string mp = p + "memory.";
    const Json& local = At(mem, "local_map_mb", where, mp);
    m.memory.local_map_mb_max = GetNum(local, "max", where, mp + "local_map_mb.");
    m.memory.local_map_mb_final = GetNum(local, "final", where, mp + "local_map_mb.");
    m.memory.keyframe_map_mb = GetNum(mem, "keyframe_map_mb", where, mp);
    m.memory.keyframes = GetInt(mem, "keyframes", where, mp);
  }

  const Json& faults = At(j, "faults", where, p);
  m.faults = faults;
  if (j.contains("matched_poses")) m.matched_poses = GetInt(j, "matched_poses", where, p);
  if (j.contains("passed")) m.passed = GetBool(j, "passed", where, p);
  if (j.contains("failure")) m.failure = GetStr(j, "failure", where, p);
  return m;
}

}  // namespace

const ModeReport* RunReport::Find(const std::string& mode) const {
  for (const auto& [name, report] : runs) {
    if (name == mode) return &report;
  }
  return nullptr;
}

Json ToJson(const Stats& s) {
  Json j;
  j["rmse"] = Num(s.rmse);
  j["mean"] = Num(s.mean);
  j["median"] = Num(s.median);
  j["std"] = Num(s.std);
  j["min"] = Num(s.min);
  j["max"] = Num(s.max);
  j["n"] = s.n;
  return j;
}

Json ToJson(const AteBlock& b) {
  Json j;
  j["trans"] = ToJson(b.trans_m);
  j["rot_deg"] = ToJson(b.rot_deg);
  return j;
}

Json ToJson(const RpeBlock& b) {
  Json j;
  j["trans"] = ToJson(b.trans_m);
  j["rot_deg"] = ToJson(b.rot_deg);
  j["delta"] = Num(b.delta);
  j["unit"] = b.unit;
  return j;
}

Json ToJson(const KittiBlock& b) {
  Json j;
  j["t_err_pct"] = Opt(b.t_err_pct);
  j["r_err_deg_per_100m"] = Opt(b.r_err_deg_per_100m);
  j["segments"] = b.segments;
  return j;
}

Json ToJson(const AlignmentBlock& b) {
  Json j;
  j["singular_values"] = Json::array();
  for (const double v : b.singular_values) j["singular_values"].push_back(Num(v));
  j["spread_ratio"] = Num(b.spread_ratio);
  j["ill_conditioned"] = b.ill_conditioned;
  j["warning"] = b.warning;
  return j;
}

Json ToJson(const ModeReport& m) {
  Json j;
  j["headline"] = m.headline;
  j["ate_anchored"] = ToJson(m.ate_anchored);
  j["align"] = m.align;
  j["ate"] = ToJson(m.ate);
  j["alignment"] = ToJson(m.alignment);
  j["rpe"] = ToJson(m.rpe);
  j["rpe_segments"] = Json::array();
  for (const RpeSegment& s : m.rpe_segments) {
    j["rpe_segments"].push_back({{"length_m", Num(s.length_m)},
                                 {"n", s.n},
                                 {"min", Num(s.min)},
                                 {"q1", Num(s.q1)},
                                 {"median", Num(s.median)},
                                 {"q3", Num(s.q3)},
                                 {"max", Num(s.max)}});
  }
  j["kitti"] = ToJson(m.kitti);
  j["drift_pct_per_100m"] = Num(m.drift_pct_per_100m);

  Json rows;
  rows["count"] = m.row_switches.count;
  rows["events"] = Json::array();
  for (const RowSwitchEvent& e : m.row_switches.events) {
    Json ej;
    ej["t_start"] = Num(e.t_start_s);
    ej["t_end"] = Num(e.t_end_s);
    ej["true_row"] = e.true_row;
    ej["est_row"] = e.est_row;
    ej["at_headland"] = e.at_headland;
    rows["events"].push_back(ej);
  }
  rows["headland_count"] = m.row_switches.headland_count;
  rows["row_correct_fraction"] = Num(m.row_switches.row_correct_fraction);
  rows["lateral_err_m"] = ToJson(m.row_switches.lateral_err_m);
  j["row_switches"] = rows;

  j["gnss_outages"] = Json::array();
  for (const OutageScore& o : m.gnss_outages) {
    Json oj;
    oj["start_s"] = Num(o.start_s);
    oj["duration_s"] = Num(o.duration_s);
    oj["max_error_m"] = Num(o.max_error_m);
    oj["error_at_end_m"] = Num(o.error_at_end_m);
    oj["recovery_s"] = Opt(o.recovery_s);
    oj["cause"] = o.cause;
    oj["pre_rmse_m"] = Num(o.pre_rmse_m);
    oj["recovery_threshold_m"] = Num(o.recovery_threshold_m);
    oj["return_status"] = o.return_status;
    oj["recovery_scored"] = o.recovery_scored;
    j["gnss_outages"].push_back(oj);
  }

  Json g;
  g["epochs"] = m.gnss.epochs;
  g["fixed"] = m.gnss.fixed;
  g["float"] = m.gnss.float_;
  g["single"] = m.gnss.single;
  g["none"] = m.gnss.none;
  g["accepted"] = m.gnss.accepted;
  g["rejected"] = m.gnss.rejected;
  j["gnss"] = g;

  Json t;
  t["scan_ms"]["median"] = Num(m.timing.scan_ms_median);
  t["scan_ms"]["p95"] = Num(m.timing.scan_ms_p95);
  t["scan_ms"]["max"] = Num(m.timing.scan_ms_max);
  t["wall_s"] = Num(m.timing.wall_s);
  t["sim_s"] = Num(m.timing.sim_s);
  t["realtime_factor"] = Num(m.timing.realtime_factor);
  j["timing"] = t;
  Json mem;
  mem["local_map_mb"]["max"] = Num(m.memory.local_map_mb_max);
  mem["local_map_mb"]["final"] = Num(m.memory.local_map_mb_final);
  mem["keyframe_map_mb"] = Num(m.memory.keyframe_map_mb);
  mem["keyframes"] = m.memory.keyframes;
  j["memory"] = mem;
  j["faults"] = m.faults;
  j["matched_poses"] = m.matched_poses;
  j["passed"] = m.passed;
  if (!m.failure.empty()) j["failure"] = m.failure;
  return j;
}

Json ToJson(const RunReport& r) {
  Json j;
  j["schema"] = r.schema;
  j["scenario"] = r.scenario;
  j["seed"] = r.seed;
  j["git"] = r.git;
  j["runs"] = Json::object();
  for (const auto& [mode, report] : r.runs) j["runs"][mode] = ToJson(report);
  j["expect"] = r.expect;
  j["passed"] = r.passed;
  return j;
}

RunReport RunReportFromJson(const Json& j, const std::string& where) {
  RunReport r;
  r.schema = GetStr(j, "schema", where, "");
  if (r.schema != kReportSchema) {
    throw FileFormatError(fmt::format("{}: key 'schema': expected \"{}\", got \"{}\"", where,
                                      kReportSchema, r.schema));
  }
  r.scenario = GetStr(j, "scenario", where, "");
  const Json& seed = At(j, "seed", where, "");
  if (!seed.is_number_unsigned() && !seed.is_number_integer()) Fail(where, "seed", "an integer");
  r.seed = seed.get<std::uint64_t>();
  r.git = GetStr(j, "git", where, "");
  const Json& runs = At(j, "runs", where, "");
  if (!runs.is_object()) Fail(where, "runs", "a map of mode to report");
  // ordered_json keeps the modes in the order the writer put them.
  for (const auto& [mode, value] : runs.items()) {
    r.runs.emplace_back(mode, ModeFromJson(value, where, "runs." + mode + "."));
  }
  r.expect = At(j, "expect", where, "");
  r.passed = GetBool(j, "passed", where, "");
  return r;
}

std::string FormatRunReport(const RunReport& report) { return ToJson(report).dump(2) + "\n"; }

void WriteRunReport(const std::string& path, const RunReport& report) {
  WriteFileAtomic(path, FormatRunReport(report));
}

RunReport ReadRunReport(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw FileFormatError(fmt::format("{}: cannot open file", path));
  std::stringstream buffer;
  buffer << file.rdbuf();
  Json j;
  try {
    j = Json::parse(buffer.str());
  } catch (const nlohmann::json::parse_error& e) {
    throw FileFormatError(fmt::format("{}: not valid JSON ({})", path, e.what()));
  }
  return RunReportFromJson(j, path);
}

}  // namespace reports
