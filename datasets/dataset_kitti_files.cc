#include "datasets/dataset_kitti_files.h"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "common/input_error.h"

namespace datasets::internal {
namespace {

namespace fs = std::filesystem;

// Parses a decimal stamp in seconds ("12.5", "1339759140.123456789", "5e-05").
bool ParseStamp(const std::string& text, double* t_s) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !std::isfinite(v)) return false;
  *t_s = v;
  return true;
}

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}

// True for the header row of a CSV file: the first line, starting with a letter (a column name)
// and not a number ("nan", "inf" and "+1" are data, and rejected or read as such).
bool IsHeader(const std::string& line, bool first) {
  if (!first || line.empty() || !std::isalpha(static_cast<unsigned char>(line[0]))) return false;
  char* end = nullptr;
  std::strtod(line.c_str(), &end);
  return end == line.c_str();
}

}  // namespace

void ForEachRow(const fs::path& file,
                char separator,
                const std::function<void(int line, const std::vector<std::string>& cells)>& fn) {
  std::error_code ec;
  if (!fs::exists(file, ec)) return;
  if (!fs::is_regular_file(file, ec)) {
    throw glio::InputError(fmt::format("{}: not a regular file", file.string()));
  }
  std::ifstream in(file);
  if (!in) throw glio::InputError(fmt::format("{}: cannot open", file.string()));
  // times.txt and poses.txt are numbers only (KITTI odometry format); the CSV files and a TUM
  // truth may start with a row of column names.
  const bool allow_header = file.filename() != "times.txt" && file.filename() != "poses.txt";
  std::string line;
  int number = 0;
  bool first = true;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    // Blank means only whitespace as std::isspace and operator>> see it (\v and \f too), so a
    // line that passes this test always yields at least one cell below.
    const std::size_t begin = line.find_first_not_of(" \t\v\f\r\n");
    if (begin == std::string::npos || line[begin] == '#') continue;
    const bool header = allow_header && IsHeader(line, first);
    first = false;
    if (header) continue;
    if (separator == ' ') {
      std::stringstream ss(line);
      std::vector<std::string> cells;
      std::string cell;
      while (ss >> cell) cells.push_back(cell);
      fn(number, cells);
    } else {
      fn(number, SplitCsv(line));
    }
  }
}

namespace {

// A FIFO, device or folder in place of a data file would block or fail obscurely: refuse it.
void RequireRegularFile(const fs::path& file) {
  std::error_code ec;
  if (!fs::exists(file, ec)) {
    throw glio::InputError(fmt::format("{}: missing (listed in times.txt)", file.string()));
  }
  if (!fs::is_regular_file(file, ec)) {
    throw glio::InputError(
        fmt::format("{}: not a regular file (a FIFO, device or folder?)", file.string()));
  }
}

}  // namespace

double Number(const fs::path& file, int line, const std::string& cell, const char* column) {
  char* end = nullptr;
  const double v = std::strtod(cell.c_str(), &end);
  while (end != nullptr && (*end == ' ' || *end == '\t')) ++end;
  if (end == cell.c_str() || *end != '\0' || !std::isfinite(v)) {
    throw glio::InputError(fmt::format("{}:{}: column {}: expected a finite number, got '{}'",
                                       file.string(), line, column, glio::OneLine(cell, 80)));
  }
  return v;
}

std::size_t Count(const fs::path& file, int line, const std::string& cell, const char* column) {
  const double v = Number(file, line, cell, column);
  if (!(v >= 0.0 && v < 0x1p53 && v == std::floor(v))) {
    throw glio::InputError(
        fmt::format("{}:{}: column {}: expected a count (a whole number >= 0), got '{}'",
                    file.string(), line, column, glio::OneLine(cell, 80)));
  }
  return static_cast<std::size_t>(v);
}

double Stamp(const fs::path& file, int line, const std::string& cell) {
  double t = 0.0;
  if (!ParseStamp(cell, &t)) {
    throw glio::InputError(
        fmt::format("{}:{}: expected a stamp in seconds, got '{}'", file.string(), line, cell));
  }
  return t;
}

fusion::PointCloud LoadScan(const fs::path& root,
                            std::size_t index,
                            double stamp_s,
                            bool* has_time) {
  const fs::path bin = root / "velodyne" / ScanName(index);
  RequireRegularFile(bin);
  std::ifstream in(bin, std::ios::binary | std::ios::ate);
  if (!in) throw glio::InputError(fmt::format("{}: missing (listed in times.txt)", bin.string()));
  const auto bytes = static_cast<std::size_t>(in.tellg());
  if (bytes % 16 != 0) {
    throw glio::InputError(
        fmt::format("{}: size {} is not a multiple of 16 (float32 x, y, z, "
                    "intensity): truncated?",
                    bin.string(), bytes));
  }
  const std::size_t n = bytes / 16;
  std::vector<float> xyzi(4 * n);
  in.seekg(0);
  in.read(reinterpret_cast<char*>(xyzi.data()), static_cast<std::streamsize>(bytes));
  fusion::PointCloud cloud;
  cloud.t_start_s = stamp_s;
  cloud.points_lidar.resize(n);
  cloud.intensity.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    cloud.points_lidar[i] = Eigen::Vector3f(xyzi[4 * i], xyzi[4 * i + 1], xyzi[4 * i + 2]);
    cloud.intensity[i] = xyzi[4 * i + 3];
  }
  const fs::path side = root / "velodyne_times" / ScanName(index);
  std::error_code ec;
  if (fs::exists(side, ec)) RequireRegularFile(side);
  std::ifstream st(side, std::ios::binary | std::ios::ate);
  *has_time = false;
  if (st) {
    const auto side_bytes = static_cast<std::size_t>(st.tellg());
    if (side_bytes != n * 6) {
      throw glio::InputError(
          fmt::format("{}: size {} but {} points need {} bytes (float32 times, "
                      "uint16 rings)",
                      side.string(), side_bytes, n, n * 6));
    }
    st.seekg(0);
    cloud.time_offset_s.resize(n);
    cloud.ring.resize(n);
    st.read(reinterpret_cast<char*>(cloud.time_offset_s.data()),
            static_cast<std::streamsize>(n * 4));
    st.read(reinterpret_cast<char*>(cloud.ring.data()), static_cast<std::streamsize>(n * 2));
    *has_time = true;
  }
  return cloud;
}

std::string ScanName(std::size_t index) { return fmt::format("{:06d}.bin", index); }

}  // namespace datasets::internal
