// The files that describe a sweep folder to someone other than the glio that planned it:
//  - sweep.json: the grid (scenario, --set, axes, seeds, title), so that `glio sweep --collect DIR`
//    can rebuild the plan and aggregate runs produced elsewhere;
//  - manifest.tsv: one line per run, "index<TAB>runs/<name><TAB>the exact `glio run` arguments"
//    (tab-separated), which each Slurm array task reads to run exactly the run of its index.
#pragma once

#include <string>
#include <vector>

#include "harness/sweep.h"

namespace harness {

inline constexpr const char* kSweepPlanSchema = "glio.sweep/1";

// Writes <out_dir>/sweep.json (atomically).
void WriteSweepPlanFile(const SweepPlan& plan,
                        const std::string& title,
                        const std::string& out_dir);

struct StoredSweep {
  SweepPlan plan;
  std::string title;
};

// Reads <out_dir>/sweep.json back into the plan it was written from; throws glio::InputError naming
// the file and key when it is missing or malformed.
StoredSweep ReadSweepPlanFile(const std::string& out_dir);

// The text of manifest.tsv for every run of the plan; `runs_root` is the folder the runs' --out
// paths start with, `threads` their --threads. Throws glio::InputError when an argument holds a tab
// or a newline (it would not survive the tab-separated line).
std::string FormatManifest(const SweepPlan& plan, const std::string& runs_root, int threads);

// Slurm's --array list of sorted, distinct indices: consecutive ones as ranges ("0-3,5,7-9").
std::string FormatArrayIndices(const std::vector<int>& indices);

}  // namespace harness
