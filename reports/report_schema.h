// The report.json schema (glio.report/1), declared once: a VisitFields per report struct, each
// key in the order the writer puts it. The writer (ToJson) and the reader (RunReportFromJson) of
// reports/report_json.cc both walk these declarations, the way the scenario loader walks the
// config structs' VisitFields (protocol: worlds/world_config.h). The report visitor protocol:
//   v.Number(name, &double)                      number; written null when not finite, read
//                                                back as NaN
//   v.Number(name, &std::optional<double>)       number, or null for nullopt
//   v.Count(name, &int or &std::uint64_t)        integer
//   v.Flag(name, &bool)                          true or false
//   v.Text(name, &std::string)                   string
//   v.Constant(name, &std::string, "value")      string that must equal "value" (the schema tag)
//   v.Numbers(name, &std::vector<double>)        list of numbers
//   v.Raw(name, &JsonValue)                      any JSON value, kept as is (faults, expect)
//   v.Section(name, [&] { ... })                 nested object
//   v.Optional(name, &std::optional<T>, [&](T& t) { ... })
//                                                nested object, not written for nullopt; a
//                                                missing key reads as nullopt
//   v.List(name, &std::vector<E>, [&](E& e) { ... })             list of objects
//   v.ByMode(name, &std::vector<std::pair<std::string, E>>, [&](E& e) { ... })
//                                                object keyed by fusion mode, in mode order
// Number, Count, Flag and Text take an optional last argument, Section and List one before the
// lambda: a Presence, how reports of older versions lack the key.
#pragma once

#include "reports/report_json.h"

namespace reports {

// How a key may be missing from a report. Default: every report has it (missing is an error).
struct Presence {
  // The key came with key `since` (of the same object): a report without `since` lacks it too,
  // and the reader keeps the struct's default; with `since`, the key is required.
  const char* since = nullptr;
  bool omit_empty = false;  // Text: not written when empty; a missing key reads as empty
};
constexpr Presence Since(const char* key) { return Presence{key, false}; }
inline constexpr Presence kOmitWhenEmpty{nullptr, true};

template <class V>
void VisitFields(Stats& s, V& v) {
  v.Number("rmse", &s.rmse);
  v.Number("mean", &s.mean);
  v.Number("median", &s.median);
  v.Number("std", &s.std);
  v.Number("min", &s.min);
  v.Number("max", &s.max);
  v.Count("n", &s.n);
}

template <class V>
void VisitFields(AteBlock& b, V& v) {
  v.Section("trans", [&] { VisitFields(b.trans_m, v); });
  v.Section("rot_deg", [&] { VisitFields(b.rot_deg, v); });
}

template <class V>
void VisitFields(RpeBlock& b, V& v) {
  v.Section("trans", [&] { VisitFields(b.trans_m, v); });
  v.Section("rot_deg", [&] { VisitFields(b.rot_deg, v); });
  v.Number("delta", &b.delta);
  v.Text("unit", &b.unit);
}

template <class V>
void VisitFields(RpeSegment& s, V& v) {
  v.Number("length_m", &s.length_m);
  v.Count("n", &s.n);
  v.Number("min", &s.min);
  v.Number("q1", &s.q1);
  v.Number("median", &s.median);
  v.Number("q3", &s.q3);
  v.Number("max", &s.max);
}

template <class V>
void VisitFields(KittiBlock& b, V& v) {
  v.Number("t_err_pct", &b.t_err_pct);
  v.Number("r_err_deg_per_100m", &b.r_err_deg_per_100m);
  v.Count("segments", &b.segments);
}

template <class V>
void VisitFields(AlignmentBlock& b, V& v) {
  v.Numbers("singular_values", &b.singular_values);
  v.Number("spread_ratio", &b.spread_ratio);
  v.Flag("ill_conditioned", &b.ill_conditioned);
  v.Text("warning", &b.warning);
}

template <class V>
void VisitFields(RowSwitchEvent& e, V& v) {
  v.Number("t_start", &e.t_start_s);
  v.Number("t_end", &e.t_end_s);
  v.Count("true_row", &e.true_row);
  v.Count("est_row", &e.est_row);
  v.Flag("at_headland", &e.at_headland);
}

template <class V>
void VisitFields(RowSwitchBlock& b, V& v) {
  v.Count("count", &b.count);
  v.List("events", &b.events, [&](RowSwitchEvent& e) { VisitFields(e, v); });
  v.Count("headland_count", &b.headland_count);
  v.Number("row_correct_fraction", &b.row_correct_fraction);
  v.Section("lateral_err_m", [&] { VisitFields(b.lateral_err_m, v); });
}

template <class V>
void VisitFields(OutageScore& o, V& v) {
  v.Number("start_s", &o.start_s);
  v.Number("duration_s", &o.duration_s);
  v.Number("max_error_m", &o.max_error_m);
  v.Number("error_at_end_m", &o.error_at_end_m);
  v.Number("recovery_s", &o.recovery_s);
  v.Text("cause", &o.cause);
  v.Number("pre_rmse_m", &o.pre_rmse_m);
  v.Number("recovery_threshold_m", &o.recovery_threshold_m);
  v.Text("return_status", &o.return_status, Since("return_status"));
  v.Flag("recovery_scored", &o.recovery_scored, Since("return_status"));
}

template <class V>
void VisitFields(GnssCounts& g, V& v) {
  v.Count("epochs", &g.epochs);
  v.Count("fixed", &g.fixed);
  v.Count("float", &g.float_);
  v.Count("single", &g.single);
  v.Count("none", &g.none);
  v.Count("accepted", &g.accepted);
  v.Count("rejected", &g.rejected);
}

template <class V>
void VisitFields(TimingBlock& t, V& v) {
  v.Section("scan_ms", [&] {
    v.Number("median", &t.scan_ms_median);
    v.Number("p95", &t.scan_ms_p95);
    v.Number("max", &t.scan_ms_max);
  });
  v.Number("wall_s", &t.wall_s);
  v.Number("sim_s", &t.sim_s);
  v.Number("realtime_factor", &t.realtime_factor);
}

template <class V>
void VisitFields(MemoryBlock& m, V& v) {
  v.Section("local_map_mb", [&] {
    v.Number("max", &m.local_map_mb_max);
    v.Number("final", &m.local_map_mb_final);
  });
  v.Number("keyframe_map_mb", &m.keyframe_map_mb);
  v.Count("keyframes", &m.keyframes);
}

// Keys added after glio.report/1 first shipped are read only from the reports that have them:
// the anchored ATE (with align, headline, alignment), the RPE segments, the memory block, the
// matched pose count, the per-mode verdict and the failure.
template <class V>
void VisitFields(ModeReport& m, V& v) {
  v.Text("headline", &m.headline, Since("ate_anchored"));
  v.Section("ate_anchored", Since("ate_anchored"), [&] { VisitFields(m.ate_anchored, v); });
  v.Optional("ate_gnss_frame", &m.ate_gnss_frame, [&](AteBlock& b) { VisitFields(b, v); });
  v.Text("align", &m.align, Since("ate_anchored"));
  v.Section("ate", [&] { VisitFields(m.ate, v); });
  v.Section("alignment", Since("ate_anchored"), [&] { VisitFields(m.alignment, v); });
  v.Section("rpe", [&] { VisitFields(m.rpe, v); });
  v.List("rpe_segments", &m.rpe_segments, Since("rpe_segments"),
         [&](RpeSegment& s) { VisitFields(s, v); });
  v.Section("kitti", [&] { VisitFields(m.kitti, v); });
  v.Number("drift_pct_per_100m", &m.drift_pct_per_100m);
  v.Section("row_switches", [&] { VisitFields(m.row_switches, v); });
  v.List("gnss_outages", &m.gnss_outages, [&](OutageScore& o) { VisitFields(o, v); });
  v.Section("gnss", [&] { VisitFields(m.gnss, v); });
  v.Section("timing", [&] { VisitFields(m.timing, v); });
  v.Section("memory", Since("memory"), [&] { VisitFields(m.memory, v); });
  v.Raw("faults", &m.faults);
  v.Count("matched_poses", &m.matched_poses, Since("matched_poses"));
  v.Flag("passed", &m.passed, Since("passed"));
  v.Text("failure", &m.failure, kOmitWhenEmpty);
}

template <class V>
void VisitFields(RunReport& r, V& v) {
  v.Constant("schema", &r.schema, kReportSchema);
  v.Text("scenario", &r.scenario);
  v.Count("seed", &r.seed);
  v.Text("git", &r.git);
  v.ByMode("runs", &r.runs, [&](ModeReport& m) { VisitFields(m, v); });
  v.Raw("expect", &r.expect);
  v.Flag("passed", &r.passed);
}

}  // namespace reports
