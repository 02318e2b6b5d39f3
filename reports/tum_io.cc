// TUM trajectory files: reading (evo's conventions) and writing.
#include "reports/tum_io.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace reports {

void Trajectory::Reserve(std::size_t n) {
  t_s.reserve(n);
  position_m.reserve(n);
  rotation.reserve(n);
}

void Trajectory::Push(double stamp_s, const Eigen::Vector3d& p_m, const Eigen::Quaterniond& q) {
  t_s.push_back(stamp_s);
  position_m.push_back(p_m);
  rotation.push_back(q.normalized());
}

Eigen::Isometry3d Trajectory::Pose(std::size_t i) const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotation[i].toRotationMatrix();
  T.translation() = position_m[i];
  return T;
}

Trajectory Trajectory::Select(const std::vector<int>& indices) const {
  Trajectory out;
  out.Reserve(indices.size());
  for (int i : indices) {
    const auto k = static_cast<std::size_t>(i);
    out.t_s.push_back(t_s[k]);
    out.position_m.push_back(position_m[k]);
    out.rotation.push_back(rotation[k]);
  }
  return out;
}

namespace {

// Splits on spaces/tabs (and a trailing '\r'); returns the fields of one line.
std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
    if (j > i) fields.push_back(line.substr(i, j - i));
    i = j;
  }
  return fields;
}

bool ParseDouble(const std::string& s, double* value) {
  errno = 0;
  char* end = nullptr;
  *value = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && errno != ERANGE && std::isfinite(*value);
}

}  // namespace

Trajectory ParseTum(const std::string& text, const std::string& name) {
  static constexpr const char* kColumns = "t x y z qx qy qz qw";
  Trajectory out;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::vector<std::string> fields = SplitFields(line);
    if (fields.empty() || fields[0][0] == '#') continue;
    if (fields.size() != 8) {
      throw glio::InputError(fmt::format("{}:{}: expected 8 numbers ({}), got {} field(s)", name,
                                         line_no, kColumns, fields.size()));
    }
    double v[8];
    for (int k = 0; k < 8; ++k) {
      if (!ParseDouble(fields[static_cast<std::size_t>(k)], &v[k])) {
        throw glio::InputError(fmt::format("{}:{}: column {} must be a finite number, got '{}'",
                                           name, line_no, k + 1,
                                           fields[static_cast<std::size_t>(k)]));
      }
    }
    // A coordinate beyond any Earth-bound trajectory (ECEF |p| is about 6.4e6 m) is not a pose:
    // 1e308 is finite, but its squares overflow every metric to inf/NaN.
    for (int k = 1; k < 4; ++k) {
      if (std::abs(v[k]) > kMaxTumCoordinate_m) {
        throw glio::InputError(
            fmt::format("{}:{}: column {} ({}) must be within +-{:g} m, got {:g}", name, line_no,
                        k + 1, "xyz"[k - 1], kMaxTumCoordinate_m, v[k]));
      }
    }
    if (std::abs(v[0]) > kMaxTumStamp_s) {
      throw glio::InputError(fmt::format("{}:{}: column 1 (t) must be within +-{:g} s, got {:g}",
                                         name, line_no, kMaxTumStamp_s, v[0]));
    }
    // Stored as x y z w in the file; Eigen's constructor takes w first.
    // Scaled by its largest component before it is normalised: the norm of (9e297, 50, 0, 0)
    // overflows to inf and normalised() gives zeros (found by tests/fuzz/fuzz_tum).
    const Eigen::Vector4d xyzw(v[4], v[5], v[6], v[7]);
    const double scale = xyzw.cwiseAbs().maxCoeff();
    if (!(scale > 1e-12)) {
      throw glio::InputError(
          fmt::format("{}:{}: quaternion (qx qy qz qw) must be non-zero", name, line_no));
    }
    out.Push(v[0], Eigen::Vector3d(v[1], v[2], v[3]), Eigen::Quaterniond(xyzw / scale));
  }
  return out;
}

Trajectory ReadTum(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    throw glio::InputError(fmt::format("{}: cannot open file ({})", path, std::strerror(errno)));
  }
  std::stringstream buffer;
  buffer << file.rdbuf();
  return ParseTum(buffer.str(), path);
}

std::string FormatTum(const Trajectory& trajectory) {
  std::string out = "# t x y z qx qy qz qw\n";
  out.reserve(trajectory.size() * 96 + out.size());
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const Eigen::Vector3d& p = trajectory.position_m[i];
    const Eigen::Quaterniond& q = trajectory.rotation[i];
    out += fmt::format("{:.9f} {:.9f} {:.9f} {:.9f} {:.12f} {:.12f} {:.12f} {:.12f}\n",
                       trajectory.t_s[i], p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w());
  }
  return out;
}

void WriteTum(const std::string& path, const Trajectory& trajectory) {
  WriteFileAtomic(path, FormatTum(trajectory));
}

void WriteFileAtomic(const std::string& path, const std::string& text) {
  // The pid keeps concurrent writers (sweep workers) from sharing a temporary file.
  const std::string tmp = fmt::format("{}.tmp.{}", path, static_cast<long>(::getpid()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      throw std::runtime_error(fmt::format("{}: cannot write ({})", tmp, std::strerror(errno)));
    }
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.flush();
    if (!out) {
      // A full disk: no temporary file is left behind.
      const std::string reason = std::strerror(errno);
      out.close();
      std::remove(tmp.c_str());
      throw std::runtime_error(fmt::format("{}: write failed ({})", path, reason));
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(tmp.c_str());
    throw std::runtime_error(fmt::format("{}: cannot rename from {} ({})", path, tmp, reason));
  }
}

}  // namespace reports
