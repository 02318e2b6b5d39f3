// glio eval: evo-compatible metrics (ATE, RPE) and KITTI figures of an estimated trajectory
// against ground truth, both TUM files. Prints a table; --json writes the ate/rpe/kitti block.
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "app/cli_common.h"
#include "metrics/metrics.h"
#include "reports/report_json.h"
#include "reports/tum_io.h"

namespace app {
namespace {

struct EvalArgs {
  std::string gt_path;
  std::string est_path;
  std::string align = "none";  // evo_ape's default
  double rpe_delta = 1.0;
  std::string rpe_unit = "f";  // evo_rpe's default: 1 frame
  double max_diff_s = metrics::kDefaultMaxTimeDiff_s;
  std::string json_path;
};

std::string StatsRow(const char* name, const reports::Stats& s) {
  return fmt::format("{:<16} {:>11.6f} {:>11.6f} {:>11.6f} {:>11.6f} {:>11.6f} {:>11.6f} {:>7}\n",
                     name, s.rmse, s.mean, s.median, s.std, s.min, s.max, s.n);
}

// The evo command lines that give the same numbers (evo's own defaults: no alignment, RPE per
// 1 frame, t_max_diff 0.01 s, translation part). posyaw has no evo flag.
std::string EvoCommands(const EvalArgs& args, const metrics::MetricsOptions& options) {
  const char* flag = options.align == metrics::AlignMode::kSe3    ? " -a"
                     : options.align == metrics::AlignMode::kSim3 ? " -as"
                                                                  : "";
  std::string common = fmt::format("tum {} {}", args.gt_path, args.est_path);
  if (options.max_time_diff_s != 0.01)
    common += fmt::format(" --t_max_diff {}", options.max_time_diff_s);
  std::string rpe = common;
  if (options.rpe_delta != 1.0 || options.rpe_unit != metrics::RpeUnit::kFrames) {
    rpe += fmt::format(" --delta {} --delta_unit {}", options.rpe_delta,
                       metrics::ToString(options.rpe_unit));
  }
  if (options.align == metrics::AlignMode::kPosYaw) {
    return "evo: posyaw alignment has no evo flag (rpg_trajectory_evaluation's posyaw); "
           "--align none and the anchored rows are evo_ape " +
           common + "\n";
  }
  return fmt::format(
      "same numbers from evo:\n  evo_ape {0}{1}\n  evo_ape {0}{1} --pose_relation angle_deg\n"
      "  evo_rpe {2}{1}\n  evo_rpe {2}{1} --pose_relation angle_deg\n",
      common, flag, rpe);
}

// The metric options of the command line; bad values are bad input.
metrics::MetricsOptions ParseOptions(const EvalArgs& args) {
  metrics::MetricsOptions options;
  if (!metrics::ParseAlignMode(args.align, &options.align)) {
    throw glio::InputError(
        fmt::format("glio eval: --align must be none, posyaw, se3 or sim3 (got '{}')", args.align),
        2);
  }
  if (!metrics::ParseRpeUnit(args.rpe_unit, &options.rpe_unit)) {
    throw glio::InputError(
        fmt::format("glio eval: --rpe-unit must be f or m (got '{}')", args.rpe_unit), 2);
  }
  if (!(args.rpe_delta > 0.0)) {
    throw glio::InputError(
        fmt::format("glio eval: --rpe-delta must be > 0 (got {})", args.rpe_delta), 2);
  }
  if (options.rpe_unit == metrics::RpeUnit::kFrames &&
      args.rpe_delta != std::floor(args.rpe_delta)) {
    throw glio::InputError(
        fmt::format("glio eval: --rpe-delta must be a whole number of frames with "
                    "--rpe-unit f (got {})",
                    args.rpe_delta),
        2);
  }
  if (!(args.max_diff_s >= 0.0)) {
    throw glio::InputError(
        fmt::format("glio eval: --max-diff must be >= 0 (got {})", args.max_diff_s), 2);
  }
  options.rpe_delta = args.rpe_delta;
  options.max_time_diff_s = args.max_diff_s;
  return options;
}

struct Evaluation {
  std::size_t gt_poses = 0;
  std::size_t est_poses = 0;
  metrics::TrajectoryMetrics metrics;
};

Evaluation Evaluate(const EvalArgs& args, const metrics::MetricsOptions& options) {
  // Inputs: malformed files are bad input (exit 2, file:line).
  const reports::Trajectory gt = reports::ReadTum(args.gt_path);
  const reports::Trajectory est = reports::ReadTum(args.est_path);
  if (gt.empty()) throw glio::InputError(fmt::format("{}: no poses", args.gt_path), 2);
  if (est.empty()) throw glio::InputError(fmt::format("{}: no poses", args.est_path), 2);

  Evaluation evaluation;
  evaluation.gt_poses = gt.size();
  evaluation.est_poses = est.size();
  metrics::TrajectoryMetrics& m = evaluation.metrics;
  try {
    m = metrics::EvaluateTrajectories(gt, est, options);
  } catch (const glio::InputError& e) {
    throw glio::InputError(
        fmt::format("glio eval: {} and {}: {}", args.gt_path, args.est_path, e.what()), 2);
  }

  // Finite inputs within bounds give finite figures; anything else is a bug, never exit 0.
  for (const double v : {m.ate.trans_m.rmse, m.ate.rot_deg.rmse, m.rpe.trans_m.rmse,
                         m.rpe.rot_deg.rmse, m.alignment.scale}) {
    if (!std::isfinite(v)) {
      throw glio::InputError(fmt::format("glio eval: {} and {}: a metric is not finite ({})",
                                         args.gt_path, args.est_path, v),
                             1);
    }
  }
  return evaluation;
}

// Table: the aligned figures, and the anchored ones beside them when an alignment was asked.
std::string FormatTable(const EvalArgs& args,
                        const metrics::MetricsOptions& options,
                        const Evaluation& evaluation) {
  const metrics::TrajectoryMetrics& m = evaluation.metrics;
  std::string out =
      fmt::format("glio eval: {} poses of {} matched {} of {} (max dt {} s), alignment {}",
                  evaluation.est_poses, args.est_path, m.association.size(), evaluation.gt_poses,
                  options.max_time_diff_s, metrics::ToString(options.align));
  if (options.align == metrics::AlignMode::kSim3)
    out += fmt::format(" (scale {:.6f})", m.alignment.scale);
  out += "\n\n";
  out += fmt::format("{:<16} {:>11} {:>11} {:>11} {:>11} {:>11} {:>11} {:>7}\n", "", "rmse", "mean",
                     "median", "std", "min", "max", "n");
  out += StatsRow("ATE trans [m]", m.ate.trans_m);
  if (m.condition.ill_conditioned) {
    out +=
        fmt::format("{:<16} (not meaningful: the alignment is ill-conditioned)\n", "ATE rot [deg]");
  } else {
    out += StatsRow("ATE rot [deg]", m.ate.rot_deg);
  }
  if (options.align != metrics::AlignMode::kNone) {
    out += StatsRow("anchored [m]", m.ate_anchored.trans_m);
    out += StatsRow("anchored [deg]", m.ate_anchored.rot_deg);
  }
  const std::string rpe_unit = options.rpe_unit == metrics::RpeUnit::kMeters ? "m" : "f";
  out += StatsRow("RPE trans [m]", m.rpe.trans_m);
  out += StatsRow("RPE rot [deg]", m.rpe.rot_deg);
  out += fmt::format("  (RPE per {} {})\n", options.rpe_delta, rpe_unit == "m" ? "m" : "frames");
  if (m.kitti.t_err_pct) {
    out += fmt::format("KITTI: t_err {:.6f} %  r_err {:.6f} deg/100 m  ({} segments)\n",
                       *m.kitti.t_err_pct, *m.kitti.r_err_deg_per_100m, m.kitti.segments);
  } else {
    out += "KITTI: no 100 m segment fits the ground truth\n";
  }
  if (m.condition.ill_conditioned) out += "warning: " + m.condition.warning + "\n";
  out += EvoCommands(args, options);
  return out;
}

void WriteJson(const EvalArgs& args,
               const metrics::MetricsOptions& options,
               const metrics::TrajectoryMetrics& m) {
  // JSON: the same ate/rpe/kitti block as report.json, at the top level.
  nlohmann::ordered_json j;
  j["schema"] = reports::kReportSchema;
  j["gt"] = args.gt_path;
  j["est"] = args.est_path;
  j["align"] = metrics::ToString(options.align);
  j["scale"] = m.alignment.scale;
  j["matched_poses"] = m.association.size();
  j["ate"] = reports::ToJson(m.ate);
  j["ate_anchored"] = reports::ToJson(m.ate_anchored);
  j["alignment"] = reports::ToJson(metrics::ToAlignmentBlock(m.condition));
  j["rpe"] = reports::ToJson(m.rpe);
  j["kitti"] = reports::ToJson(m.kitti);
  try {
    reports::WriteFileAtomic(args.json_path, j.dump(2) + "\n");
  } catch (const std::runtime_error& e) {
    throw glio::InputError(e.what(), 1);
  }
}

void RunEval(const EvalArgs& args) {
  const metrics::MetricsOptions options = ParseOptions(args);
  const Evaluation evaluation = Evaluate(args, options);
  std::fputs(FormatTable(args, options, evaluation).c_str(), stdout);
  if (!args.json_path.empty()) WriteJson(args, options, evaluation.metrics);
}

}  // namespace

void RegisterEval(CLI::App& app) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* cmd = app.add_subcommand(
      "eval",
      "Metrics (ATE, RPE as evo_ape/evo_rpe compute them; KITTI t_err/r_err) of an estimated "
      "trajectory against ground truth");
  cmd->add_option("gt", args->gt_path, "Ground-truth trajectory (TUM: t x y z qx qy qz qw)")
      ->type_name("GT.tum")
      ->required();
  cmd->add_option("est", args->est_path, "Estimated trajectory (TUM)")
      ->type_name("EST.tum")
      ->required();
  cmd->add_option("--align", args->align,
                  "Alignment of the estimate onto the truth: none (default, as evo_ape), posyaw "
                  "(translation + yaw, as rpg_trajectory_evaluation), se3 (evo -a) or sim3 "
                  "(evo -as)")
      ->type_name("none|posyaw|se3|sim3");
  cmd->add_option("--rpe-delta", args->rpe_delta, "RPE pair distance (default 1, as evo_rpe)")
      ->type_name("D");
  cmd->add_option("--rpe-unit", args->rpe_unit,
                  "RPE delta unit: f (frames, default, as evo_rpe) or m (metres)")
      ->type_name("f|m");
  cmd->add_option("--max-diff", args->max_diff_s,
                  "Largest time difference of associated poses in seconds (default 0.01)")
      ->type_name("S");
  cmd->add_option("--json", args->json_path, "Also write the ate/rpe/kitti block as JSON")
      ->type_name("OUT.json");
  cmd->callback([args] { RunEval(*args); });
}

}  // namespace app
