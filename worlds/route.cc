// Lanes and the serpentine route with headland U-turns.
#include "worlds/route.h"

#include <algorithm>
#include <cmath>

#include "common/units.h"
#include "worlds/layout.h"

using glio::units::kPi;

namespace worlds {

namespace {

constexpr double kLineStepM = 0.5;  // sampling of row and lane polylines

std::vector<Eigen::Vector2d> AlongRow(const WorldConfig& config, double y_offset_m) {
  const int n = std::max(1, static_cast<int>(std::ceil(config.row_length_m / kLineStepM)));
  std::vector<Eigen::Vector2d> line;
  line.reserve(n + 1);
  for (int k = 0; k <= n; ++k) {
    const double x = config.row_length_m * k / n;
    line.emplace_back(x, y_offset_m + RowBowM(config, x));
  }
  return line;
}

// Route under construction: target speeds per point, later smoothed.
class PathBuilder {
 public:
  void Add(const Eigen::Vector2d& xy, int lane, double speed) {
    RoutePoint p;
    p.xy_m = xy;
    p.lane = lane;
    p.speed_mps = speed;
    points_.push_back(p);
  }
  const Eigen::Vector2d& Last() const { return points_.back().xy_m; }

  // Straight to `to`, excluding the current end point.
  void Straight(const Eigen::Vector2d& to, int lane, double speed) {
    const Eigen::Vector2d from = Last();
    const double length = (to - from).norm();
    if (length < 1e-9) return;
    const int n = static_cast<int>(std::ceil(length / kRouteStepM));
    for (int k = 1; k <= n; ++k)
      Add(from + (to - from) * (static_cast<double>(k) / n), lane, speed);
  }

  // Arc about `centre` from the current end point, sweeping `sweep_rad` (> 0 counter-clockwise).
  void Arc(const Eigen::Vector2d& centre, double sweep_rad, double speed) {
    const Eigen::Vector2d d = Last() - centre;
    const double radius = d.norm();
    const double a0 = std::atan2(d.y(), d.x());
    const int n =
        std::max(1, static_cast<int>(std::ceil(std::abs(sweep_rad) * radius / kRouteStepM)));
    for (int k = 1; k <= n; ++k) {
      const double a = a0 + sweep_rad * k / n;
      Add(centre + radius * Eigen::Vector2d(std::cos(a), std::sin(a)), -1, speed);
    }
  }

  std::vector<RoutePoint>& points() { return points_; }

 private:
  std::vector<RoutePoint> points_;
};

// Signed sweep from angle a0 to a1 going counter-clockwise (ccw) or clockwise.
double Sweep(const Eigen::Vector2d& centre,
             const Eigen::Vector2d& from,
             const Eigen::Vector2d& to,
             bool ccw) {
  const double a0 = std::atan2(from.y() - centre.y(), from.x() - centre.x());
  const double a1 = std::atan2(to.y() - centre.y(), to.x() - centre.x());
  const double ccw_sweep = std::fmod(a1 - a0 + 4.0 * kPi, 2.0 * kPi);
  return ccw ? ccw_sweep : -std::fmod(a0 - a1 + 4.0 * kPi, 2.0 * kPi);
}

// Headland U-turn from the current end point (heading `dir` * x) to the point `lateral_m` away
// in y (same x), arriving heading -dir * x. Built in the local frame (u forward, w left).
void UTurn(double dir, double lateral_m, double radius, double speed, PathBuilder* path) {
  const Eigen::Vector2d origin = path->Last();
  const double w_target = dir * lateral_m;  // left of +x is +y, left of -x is -y
  const double side = w_target >= 0.0 ? 1.0 : -1.0;
  const double gap = std::abs(w_target);
  // Local (u, w) with w mirrored to the turn side -> orchard xy; `ccw_local` is the sense of
  // rotation in (u, w) before mirroring.
  auto to_xy = [&](double u, double w) {
    return Eigen::Vector2d(origin.x() + dir * u, origin.y() + dir * side * w);
  };
  const bool flips = side < 0.0;  // the mirrored map (u, w) -> xy has determinant `side`
  auto arc = [&](double cu, double cw, double tu, double tw, bool ccw_local) {
    const Eigen::Vector2d centre = to_xy(cu, cw);
    const bool ccw = ccw_local != flips;
    path->Arc(centre, Sweep(centre, path->Last(), to_xy(tu, tw), ccw), speed);
  };

  if (gap >= 2.0 * radius) {
    // Quarter circle, straight across the headland, quarter circle.
    arc(0.0, radius, radius, radius, true);
    path->Straight(to_xy(radius, gap - radius), -1, speed);
    arc(0.0, gap - radius, 0.0, gap, true);
  } else {
    // Bulb turn: right about C1, left about C2 (externally tangent to both), right about C3.
    const double c = std::sqrt(4.0 * radius * radius - std::pow(0.5 * gap + radius, 2));
    const Eigen::Vector2d c1(0.0, -radius), c2(c, 0.5 * gap), c3(0.0, gap + radius);
    const Eigen::Vector2d t1 = 0.5 * (c1 + c2), t2 = 0.5 * (c2 + c3);
    arc(c1.x(), c1.y(), t1.x(), t1.y(), false);
    arc(c2.x(), c2.y(), t2.x(), t2.y(), true);
    arc(c3.x(), c3.y(), 0.0, gap, false);
  }
}

// Lane centre line driven from one end to the other, excluding the current end point.
void DriveLane(const WorldConfig& config, int lane, double dir, double speed, PathBuilder* path) {
  const int n = std::max(1, static_cast<int>(std::ceil(config.row_length_m / kRouteStepM)));
  for (int k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) / n;
    const double x = dir > 0.0 ? t * config.row_length_m : (1.0 - t) * config.row_length_m;
    const Eigen::Vector2d xy(x, LaneCentreY(config, lane, x));
    if ((xy - path->Last()).norm() < 1e-9) {
      path->points().back().lane = lane;
      continue;
    }
    path->Add(xy, lane, speed);
  }
}

// Heading, arc length and acceleration-limited speed (zero at the end).
void Finish(std::vector<RoutePoint>* points) {
  std::vector<RoutePoint>& p = *points;
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d d = i + 1 < n ? p[i + 1].xy_m - p[i].xy_m : p[i].xy_m - p[i - 1].xy_m;
    p[i].heading_rad = std::atan2(d.y(), d.x());
    p[i].s_m = i == 0 ? 0.0 : p[i - 1].s_m + (p[i].xy_m - p[i - 1].xy_m).norm();
  }
  p.back().speed_mps = 0.0;
  p.front().speed_mps = std::min(p.front().speed_mps, 0.3);
  for (std::size_t i = 1; i < n; ++i) {
    const double ds = p[i].s_m - p[i - 1].s_m;
    const double v_max =
        std::sqrt(p[i - 1].speed_mps * p[i - 1].speed_mps + 2.0 * kRouteAccelMps2 * ds);
    p[i].speed_mps = std::min(p[i].speed_mps, v_max);
  }
  for (std::size_t i = n - 1; i-- > 0;) {
    const double ds = p[i + 1].s_m - p[i].s_m;
    const double v_max =
        std::sqrt(p[i + 1].speed_mps * p[i + 1].speed_mps + 2.0 * kRouteAccelMps2 * ds);
    p[i].speed_mps = std::min(p[i].speed_mps, v_max);
  }
}

}  // namespace

std::vector<TreeRow> BuildRows(const WorldConfig& config) {
  std::vector<TreeRow> rows;
  for (int r = 0; r < config.rows; ++r) {
    rows.push_back(TreeRow{r, AlongRow(config, r * config.row_spacing_m)});
  }
  return rows;
}

std::vector<Lane> BuildLanes(const WorldConfig& config) {
  std::vector<Lane> lanes;
  for (int i = 0; i + 1 < config.rows; ++i) {
    lanes.push_back(Lane{i, AlongRow(config, (i + 0.5) * config.row_spacing_m)});
  }
  return lanes;
}

std::vector<int> LaneOrder(const WorldConfig& world, const RouteConfig& route) {
  const int lanes = world.rows - 1;
  const int start = std::clamp(route.start_row, 0, std::max(0, lanes - 1));
  std::vector<int> order;
  if (lanes <= 0) return order;
  if (route.route == "single_row") {
    order.push_back(start);
    if (lanes > 1) order.push_back(start + 1 < lanes ? start + 1 : start - 1);
    return order;
  }
  for (int i = start; i < lanes; ++i) order.push_back(i);
  for (int i = start - 1; i >= 0; --i) order.push_back(i);
  return order;
}

double TurnReachM(const WorldConfig& world, const RouteConfig& route, int lane_gap) {
  const double gap = lane_gap * world.row_spacing_m;
  const double r = route.turn_radius_m;
  if (gap >= 2.0 * r) return kTurnRunOutM + r;
  return kTurnRunOutM + std::sqrt(4.0 * r * r - std::pow(0.5 * gap + r, 2)) + r;
}

Route PlanRoute(const WorldConfig& world, const RouteConfig& route) {
  Route result;
  const std::vector<int> order = LaneOrder(world, route);
  if (order.empty()) return result;
  const double speed = route.speed_mps;
  const double turn_speed = kTurnSpeedFraction * speed;

  PathBuilder path;
  path.Add(Eigen::Vector2d(-kRouteLeadM, LaneCentreY(world, order.front(), 0.0)), -1, speed);
  double dir = 1.0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const int lane = order[k];
    path.Straight(
        Eigen::Vector2d(dir > 0.0 ? 0.0 : world.row_length_m, LaneCentreY(world, lane, 0.0)), -1,
        speed);
    DriveLane(world, lane, dir, speed, &path);
    const double x_end = dir > 0.0 ? world.row_length_m : 0.0;
    if (k + 1 == order.size()) {
      path.Straight(Eigen::Vector2d(x_end + dir * kRouteLeadM, path.Last().y()), -1, speed);
      break;
    }
    path.Straight(Eigen::Vector2d(x_end + dir * kTurnRunOutM, path.Last().y()), -1, speed);
    const double lateral = LaneCentreY(world, order[k + 1], x_end) - path.Last().y();
    UTurn(dir, lateral, route.turn_radius_m, turn_speed, &path);
    dir = -dir;
  }
  result.points = std::move(path.points());
  Finish(&result.points);
  return result;
}

}  // namespace worlds
