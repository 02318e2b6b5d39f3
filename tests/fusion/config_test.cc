// Tests fusion/config: the defaults validate, each cross-field rule fires, VisitFields lists
// every key with a range that contains its default, Validate checks those ranges naming the key,
// and the Odometry constructor refuses what Validate rejects.
#include "fusion/config.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "fusion/odometry.h"

namespace fusion {
namespace {

struct RangeChecker {
  int count = 0;
  std::vector<std::string> bad;
  template <class T>
  void Value(const char* name, T* field, T lo, T hi) {
    ++count;
    if (*field < lo || *field > hi) bad.push_back(name);
  }
  void Flag(const char*, bool*) { ++count; }
  template <class F>
  void Section(const char*, F&& body) {
    body();
  }
  template <class T, class L>
  void Choice(const char*, T*, const L&) {
    ++count;
  }
  template <class T>
  void Choice(const char*, T*, std::initializer_list<std::pair<const char*, T>>) {
    ++count;
  }
};

TEST(Config, DefaultsValidate) {
  Config c;
  EXPECT_TRUE(Validate(c).empty());
  RangeChecker v;
  VisitFields(c, v);
  EXPECT_TRUE(v.bad.empty()) << v.bad.front();
  EXPECT_EQ(v.count, 67);
}

TEST(Config, RangesMustBeOrdered) {
  Config c;
  c.map.min_range_m = 70.0;
  EXPECT_EQ(Validate(c).size(), 1u);
  c = Config();
  c.map.max_range_m = 8.0;
  c.map.voxel_size_m = 5.0;
  EXPECT_EQ(Validate(c).size(), 1u);
  c = Config();
  c.gnss.yaw_freeze_m = 1.0;
  EXPECT_EQ(Validate(c).size(), 1u);
  c = Config();
  c.gnss.sigma_float_m = 0.001;
  EXPECT_EQ(Validate(c).size(), 1u);
  c = Config();
  c.ground.normal_cell_m = 0.5;
  EXPECT_EQ(Validate(c).size(), 1u);
  c = Config();
  c.map.max_range_m = 200.0;
  c.ground.cell_m = 0.1;  // a 4000 x 4000 column grid
  EXPECT_EQ(Validate(c).size(), 1u);
  c = Config();
  c.map.self_box_m = 200.0;
  EXPECT_FALSE(Validate(c).empty());
}

TEST(Config, ValidateChecksTheDeclaredRanges) {
  Config c;
  c.map.voxel_size_m = 0.0;
  const std::vector<std::string> errors = Validate(c);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors.front(), "fusion.voxel_size_m: must be in [0.05, 5], got 0");
  c = Config();
  c.ground.band_m = 3.0;  // keys of a section carry its name
  ASSERT_EQ(Validate(c).size(), 1u);
  EXPECT_EQ(Validate(c).front().rfind("fusion.ground.band_m: ", 0), 0u) << Validate(c).front();
  c = Config();
  c.observer.gamma4 = std::nan("");
  ASSERT_EQ(Validate(c).size(), 1u);
  EXPECT_EQ(Validate(c).front().rfind("fusion.gamma4: ", 0), 0u) << Validate(c).front();
}

TEST(Config, OdometryRefusesAnInvalidConfig) {
  EXPECT_NO_THROW(Odometry(Config{}, Extrinsics{}));
  Config c;
  c.map.voxel_size_m = 0.0;
  try {
    Odometry odometry(c, Extrinsics{});
    ADD_FAILURE() << "an invalid config was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("fusion.voxel_size_m"), std::string::npos) << e.what();
  }
  c = Config();
  c.map.min_range_m = 70.0;  // in range, but not below max_range_m
  EXPECT_THROW(Odometry(c, Extrinsics{}), std::invalid_argument);
}

}  // namespace
}  // namespace fusion
