// Tests fusion/config: the defaults validate, each cross-field rule fires, VisitFields lists
// every key with a range that contains its default.
#include "fusion/config.h"

#include <gtest/gtest.h>

#include <string>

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
  EXPECT_EQ(v.count, 57);
}

TEST(Config, RangesMustBeOrdered) {
  Config c;
  c.min_range_m = 70.0;
  EXPECT_EQ(Validate(c).size(), 1u);
  c = Config();
  c.voxel_size_m = 40.0;
  EXPECT_EQ(Validate(c).size(), 1u);
  c = Config();
  c.gnss_yaw_freeze_m = 1.0;
  EXPECT_EQ(Validate(c).size(), 1u);
  c = Config();
  c.gnss_sigma_float_m = 0.001;
  EXPECT_EQ(Validate(c).size(), 1u);
  c = Config();
  c.ground.normal_cell_m = 0.5;
  EXPECT_EQ(Validate(c).size(), 1u);
  c = Config();
  c.max_range_m = 200.0;
  c.ground.cell_m = 0.1;  // a 4000 x 4000 column grid
  EXPECT_EQ(Validate(c).size(), 1u);
  c = Config();
  c.self_box_m = 200.0;
  EXPECT_FALSE(Validate(c).empty());
}

}  // namespace
}  // namespace fusion
