// errors.csv and gnss_fixes.csv writers and readers.
#include "reports/csv_io.h"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

#include "reports/tum_io.h"

namespace reports {

namespace {

constexpr const char* kErrorsHeader =
    "mode,t,trans_err_m,rot_err_deg,lateral_err_m,gnss_state,clear_sats,true_lane,est_lane";
constexpr const char* kGnssHeader = "t,x,y,z,state,accepted";

std::vector<std::string> SplitComma(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) {
    if (!field.empty() && field.back() == '\r') field.pop_back();
    out.push_back(field);
  }
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

// Reads the lines of a CSV with the expected header; calls row(fields, line_no) for each row.
template <class RowFn>
void ReadCsv(const std::string& path, const char* header, std::size_t columns, RowFn row) {
  std::ifstream in(path);
  if (!in) throw glio::InputError(fmt::format("{}: cannot open file", path));
  std::string line;
  int line_no = 0;
  if (!std::getline(in, line) || (++line_no, line.rfind(header, 0) != 0)) {
    throw glio::InputError(fmt::format("{}:1: expected the header '{}'", path, header));
  }
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> f = SplitComma(line);
    if (f.size() != columns) {
      throw glio::InputError(fmt::format("{}:{}: expected {} comma-separated columns, got {}", path,
                                         line_no, columns, f.size()));
    }
    row(f, line_no);
  }
}

double Number(const std::string& s, const std::string& path, int line_no, const char* column) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE) {
    throw glio::InputError(
        fmt::format("{}:{}: column '{}' must be a number, got '{}'", path, line_no, column, s));
  }
  return v;
}

int Integer(const std::string& s, const std::string& path, int line_no, const char* column) {
  const double v = Number(s, path, line_no, column);
  // The range first: casting 1e51 to int is undefined (found by tests/fuzz/fuzz_csv).
  if (!(v == std::floor(v) && std::abs(v) <= std::numeric_limits<int>::max())) {
    throw glio::InputError(
        fmt::format("{}:{}: column '{}' must be an integer (at most {} in size), got '{}'", path,
                    line_no, column, std::numeric_limits<int>::max(), s));
  }
  return static_cast<int>(v);
}

}  // namespace

std::string FormatErrorsCsv(const std::vector<ErrorRow>& rows) {
  std::string out = std::string(kErrorsHeader) + "\n";
  out.reserve(rows.size() * 64 + out.size());
  for (const ErrorRow& r : rows) {
    out += fmt::format("{},{:.6f},{:.6f},{:.6f},{:.6f},{},{},{},{}\n", r.mode, r.t_s, r.trans_err_m,
                       r.rot_err_deg, r.lateral_err_m, r.gnss_state, r.clear_sats, r.true_lane,
                       r.est_lane);
  }
  return out;
}

void WriteErrorsCsv(const std::string& path, const std::vector<ErrorRow>& rows) {
  WriteFileAtomic(path, FormatErrorsCsv(rows));
}

std::vector<ErrorRow> ReadErrorsCsv(const std::string& path) {
  std::vector<ErrorRow> rows;
  ReadCsv(path, kErrorsHeader, 9, [&](const std::vector<std::string>& f, int ln) {
    ErrorRow r;
    r.mode = f[0];
    r.t_s = Number(f[1], path, ln, "t");
    r.trans_err_m = Number(f[2], path, ln, "trans_err_m");
    r.rot_err_deg = Number(f[3], path, ln, "rot_err_deg");
    r.lateral_err_m = Number(f[4], path, ln, "lateral_err_m");
    r.gnss_state = f[5];
    r.clear_sats = Integer(f[6], path, ln, "clear_sats");
    r.true_lane = Integer(f[7], path, ln, "true_lane");
    r.est_lane = Integer(f[8], path, ln, "est_lane");
    rows.push_back(r);
  });
  return rows;
}

std::string FormatGnssCsv(const std::vector<GnssPoint>& points) {
  std::string out = std::string(kGnssHeader) + "\n";
  for (const GnssPoint& p : points) {
    out += fmt::format("{:.6f},{:.4f},{:.4f},{:.4f},{},{}\n", p.t_s, p.position_m.x(),
                       p.position_m.y(), p.position_m.z(), p.state,
                       p.accepted < 0 ? std::string() : std::to_string(p.accepted));
  }
  return out;
}

void WriteGnssCsv(const std::string& path, const std::vector<GnssPoint>& points) {
  WriteFileAtomic(path, FormatGnssCsv(points));
}

std::vector<GnssPoint> ReadGnssCsv(const std::string& path) {
  std::vector<GnssPoint> points;
  ReadCsv(path, kGnssHeader, 6, [&](const std::vector<std::string>& f, int ln) {
    GnssPoint p;
    p.t_s = Number(f[0], path, ln, "t");
    p.position_m = Eigen::Vector3d(Number(f[1], path, ln, "x"), Number(f[2], path, ln, "y"),
                                   Number(f[3], path, ln, "z"));
    p.state = f[4];
    p.accepted = f[5].empty() ? -1 : Integer(f[5], path, ln, "accepted");
    points.push_back(p);
  });
  return points;
}

}  // namespace reports
