// `glio compare`: several run folders (or sweep points) side by side: compare.csv (one row per
// run and mode), compare.png (headline ATE and worst outage error per mode, one bar per run)
// and index.html (the table, the figure, links to each run's page).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "reports/raster.h"
#include "reports/report_json.h"

namespace reports {

struct ComparedRun {
  std::string label;  // the folder as the user gave it
  RunReport report;
};

std::string FormatCompareCsv(const std::vector<ComparedRun>& runs);
Canvas RenderCompare(const std::vector<ComparedRun>& runs, int width_px = 1600);
// `links`: each run's index.html relative to the output folder (same order as runs).
std::string RenderCompareHtml(const std::vector<ComparedRun>& runs,
                              const std::vector<std::string>& links);

// Writes compare.csv, compare.png and index.html into `dir` (created).
void WriteCompare(const std::vector<ComparedRun>& runs,
                  const std::vector<std::string>& links,
                  const std::string& dir);

}  // namespace reports
