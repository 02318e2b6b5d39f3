// The ground truth of `glio replay --gt FILE`: a TUM trajectory or KITTI poses, one per scan.
#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "common/input_error.h"
#include "replay/replay.h"

namespace replay {

reports::Trajectory ReadGroundTruthFile(const std::string& path,
                                        const std::vector<double>& scan_stamps_s,
                                        const Eigen::Isometry3d& T_body_lidar) {
  std::ifstream in(path);
  if (!in) throw glio::InputError(fmt::format("--gt {}: cannot open the file", path));
  std::stringstream text;
  text << in.rdbuf();
  // The column count of the first data line decides: 8 TUM, 12 KITTI.
  std::istringstream lines(text.str());
  std::string line;
  std::size_t columns = 0;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream cells(line);
    std::string cell;
    while (cells >> cell) ++columns;
    if (columns > 0) break;
  }
  if (columns == 8) {
    try {
      return reports::ParseTum(text.str(), path);
    } catch (const glio::InputError& e) {
      throw glio::InputError(fmt::format("--gt {}", e.what()));
    }
  }
  if (columns != 12) {
    throw glio::InputError(
        fmt::format("--gt {}: expected TUM (8 columns: t x y z qx qy qz qw) or "
                    "KITTI (12 numbers: 3x4 row major), got {} column(s)",
                    path, columns));
  }
  reports::Trajectory out;
  std::istringstream rows(text.str());
  int number = 0;
  std::size_t scan = 0;
  while (std::getline(rows, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream cells(line);
    std::vector<double> v;
    std::string cell;
    while (cells >> cell) {
      char* end = nullptr;
      const double x = std::strtod(cell.c_str(), &end);
      if (end == cell.c_str() || *end != '\0' || !std::isfinite(x)) {
        throw glio::InputError(
            fmt::format("--gt {}:{}: expected a finite number, got '{}'", path, number, cell));
      }
      v.push_back(x);
    }
    if (v.size() != 12) {
      throw glio::InputError(fmt::format("--gt {}:{}: expected 12 numbers (KITTI 3x4), got {}",
                                         path, number, v.size()));
    }
    if (scan >= scan_stamps_s.size()) {
      throw glio::InputError(fmt::format("--gt {}:{}: more KITTI poses than the dataset's {} scans",
                                         path, number, scan_stamps_s.size()));
    }
    Eigen::Isometry3d P = Eigen::Isometry3d::Identity();
    for (int k = 0; k < 12; ++k) P.matrix()(k / 4, k % 4) = v[static_cast<std::size_t>(k)];
    const Eigen::Isometry3d T = T_body_lidar * P * T_body_lidar.inverse();
    out.Push(scan_stamps_s[scan++], T.translation(), Eigen::Quaterniond(T.linear()));
  }
  if (scan != scan_stamps_s.size()) {
    throw glio::InputError(
        fmt::format("--gt {}: {} KITTI poses for {} scans (one per scan expected)", path, scan,
                    scan_stamps_s.size()));
  }
  return out;
}

}  // namespace replay
