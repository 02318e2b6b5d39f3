// Validation of the fusion configuration: the single-key ranges VisitFields declares, then the
// cross-field rules. The scenario loader (harness/) reads the same ranges through VisitFields,
// so a loaded scenario only ever fails the cross-field rules here; the Odometry constructor
// refuses any config this rejects (a Config built in code, a test or a benchmark).
#include "fusion/config.h"

#include <initializer_list>
#include <sstream>
#include <utility>

namespace fusion {
namespace {

// A VisitFields visitor (protocol: worlds/world_config.h) that checks every value against its
// declared inclusive range; NaN fails.
class RangeCheck {
 public:
  explicit RangeCheck(std::vector<std::string>* errors) : errors_(errors) {}

  template <class T, class L, class H>
  void Value(const char* name, T* field, L min, H max) {
    const T value = *field;
    if (value >= static_cast<T>(min) && value <= static_cast<T>(max)) return;
    std::ostringstream s;
    s << prefix_ << name << ": must be in [" << min << ", " << max << "], got " << value;
    errors_->push_back(s.str());
  }
  void Flag(const char*, bool*) {}
  template <class T>
  void Choice(const char*, T*, std::initializer_list<std::pair<const char*, T>>) {}
  template <class F>
  void Section(const char* name, F&& body) {
    const std::string outer = prefix_;
    prefix_ += std::string(name) + ".";
    body();
    prefix_ = outer;
  }

 private:
  std::vector<std::string>* errors_;
  std::string prefix_ = "fusion.";
};

}  // namespace

std::vector<std::string> Validate(const Config& config) {
  std::vector<std::string> errors;
  Config visited = config;  // VisitFields takes a mutable config; RangeCheck only reads
  RangeCheck range(&errors);
  VisitFields(visited, range);

  const Config& c = config;
  auto fail = [&](const std::string& what, double a, double b) {
    std::ostringstream s;
    s << what << " (got " << a << ", " << b << ")";
    errors.push_back(s.str());
  };
  if (c.map.keyframe_distance_m <= 0.0) errors.push_back("fusion.keyframe_distance_m must be > 0");
  if (c.map.max_range_m <= c.map.min_range_m) {
    fail("fusion.max_range_m must be > fusion.min_range_m", c.map.max_range_m, c.map.min_range_m);
  }
  if (c.map.self_box_m * 0.5 >= c.map.max_range_m) {
    fail("fusion.self_box_m / 2 must be < fusion.max_range_m", c.map.self_box_m, c.map.max_range_m);
  }
  if (c.map.voxel_size_m * 2.0 > c.map.max_range_m) {
    fail("fusion.voxel_size_m must be <= fusion.max_range_m / 2", c.map.voxel_size_m,
         c.map.max_range_m);
  }
  if (c.gnss.yaw_freeze_m < c.gnss.yaw_baseline_m) {
    fail("fusion.gnss_yaw_freeze_m must be >= fusion.gnss_yaw_baseline_m", c.gnss.yaw_freeze_m,
         c.gnss.yaw_baseline_m);
  }
  if (c.gnss.sigma_float_m < c.gnss.sigma_fixed_m || c.gnss.sigma_single_m < c.gnss.sigma_float_m) {
    fail("fusion.gnss_sigma_*_m must grow fixed <= float <= single", c.gnss.sigma_fixed_m,
         c.gnss.sigma_single_m);
  }
  // The classifier's column grid covers +-max_range_m: at most 2048 columns across (16 MB).
  if (c.icp.ground_plane_residual && 2.0 * c.map.max_range_m / c.ground.cell_m > 2048.0) {
    fail("fusion.ground.cell_m must be >= fusion.max_range_m / 1024", c.ground.cell_m,
         c.map.max_range_m);
  }
  if (c.ground.normal_cell_m < c.ground.cell_m) {
    fail("fusion.ground.normal_cell_m must be >= fusion.ground.cell_m", c.ground.normal_cell_m,
         c.ground.cell_m);
  }
  return errors;
}

}  // namespace fusion
