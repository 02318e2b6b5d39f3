// Cross-field rules of the fusion configuration.
#include "fusion/config.h"

#include <sstream>

namespace fusion {

std::vector<std::string> Validate(const Config& c) {
  std::vector<std::string> errors;
  auto fail = [&](const std::string& what, double a, double b) {
    std::ostringstream s;
    s << what << " (got " << a << ", " << b << ")";
    errors.push_back(s.str());
  };
  if (c.keyframe_distance_m <= 0.0) errors.push_back("fusion.keyframe_distance_m must be > 0");
  if (c.max_range_m <= c.min_range_m) {
    fail("fusion.max_range_m must be > fusion.min_range_m", c.max_range_m, c.min_range_m);
  }
  if (c.self_box_m * 0.5 >= c.max_range_m) {
    fail("fusion.self_box_m / 2 must be < fusion.max_range_m", c.self_box_m, c.max_range_m);
  }
  if (c.voxel_size_m * 2.0 > c.max_range_m) {
    fail("fusion.voxel_size_m must be <= fusion.max_range_m / 2", c.voxel_size_m, c.max_range_m);
  }
  if (c.gnss_yaw_freeze_m < c.gnss_yaw_baseline_m) {
    fail("fusion.gnss_yaw_freeze_m must be >= fusion.gnss_yaw_baseline_m", c.gnss_yaw_freeze_m,
         c.gnss_yaw_baseline_m);
  }
  if (c.gnss_sigma_float_m < c.gnss_sigma_fixed_m || c.gnss_sigma_single_m < c.gnss_sigma_float_m) {
    fail("fusion.gnss_sigma_*_m must grow fixed <= float <= single", c.gnss_sigma_fixed_m,
         c.gnss_sigma_single_m);
  }
  // The classifier's column grid covers +-max_range_m: at most 2048 columns across (16 MB).
  if (c.ground_plane_residual && 2.0 * c.max_range_m / c.ground.cell_m > 2048.0) {
    fail("fusion.ground.cell_m must be >= fusion.max_range_m / 1024", c.ground.cell_m,
         c.max_range_m);
  }
  if (c.ground.normal_cell_m < c.ground.cell_m) {
    fail("fusion.ground.normal_cell_m must be >= fusion.ground.cell_m", c.ground.normal_cell_m,
         c.ground.cell_m);
  }
  return errors;
}

}  // namespace fusion
