// The realism statistics: one short simulation of the scenario (no fusion), a static IMU record,
// a LiDAR sweep at a flat wall and the wind model, each set beside its published figure.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

#include "common/units.h"
#include "harness/loop.h"
#include "harness/realism.h"
#include "harness/realism_stats.h"
#include "sim/embree_scene.h"
#include "sim/simulator.h"
#include "sim/wind.h"
#include "worlds/foliage.h"
#include "worlds/generate.h"
#include "worlds/terrain_roughness.h"

using glio::units::kPi;

namespace harness {
namespace {

// What the simulation run collects.
struct RunSamples {
  std::vector<Eigen::Vector3d> standstill_a, standstill_b;  // canopy points of two still sweeps
  std::vector<double> canopy_depth;                         // r / R of canopy returns
  std::vector<double> vertical_accel_mps2;                  // IMU z while driving
  std::vector<sim::GnssTruth> gnss;
  std::vector<std::pair<fusion::GnssStatus, double>> reported_sigma_h_m;  // per fix
};

RunSamples SimulateRun(const Scenario& scenario, const worlds::World& world) {
  RunSamples out;
  const sim::SimSetup setup = MakeSimSetup(scenario);
  const sim::SimModel model(world, setup);
  sim::SimState state = sim::MakeSimState(model);
  const CanopyIndex canopy(world);
  double speed_mps = 0.0;
  Eigen::Vector3d last_p = Eigen::Vector3d::Constant(std::nan(""));
  double last_t = 0.0;
  int still_sweeps = 0, sweep = 0;
  while (std::optional<sim::Message> msg = sim::Next(model, &state)) {
    if (const auto* truth = sim::Get<sim::TruthSample>(*msg)) {
      const Eigen::Vector3d p = truth->T_world_body.translation();
      if (std::isfinite(last_p.x()) && truth->t_s > last_t) {
        speed_mps = (p - last_p).norm() / (truth->t_s - last_t);
      }
      last_p = p;
      last_t = truth->t_s;
    } else if (const auto* imu = sim::Get<fusion::ImuSample>(*msg)) {
      if (speed_mps > 0.5) out.vertical_accel_mps2.push_back(imu->accel_mps2.z());
    } else if (const auto* fix = sim::Get<fusion::GnssFix>(*msg)) {
      if (fix->status != fusion::GnssStatus::kNone) {
        out.reported_sigma_h_m.emplace_back(fix->status, std::sqrt(fix->position_cov_enu_m2(0, 0)));
      }
    } else if (const auto* gt = sim::Get<sim::GnssTruth>(*msg)) {
      out.gnss.push_back(*gt);
    } else if (const auto* cloud = sim::Get<fusion::PointCloud>(*msg)) {
      ++sweep;
      const bool still = speed_mps < 0.01 && msg->t_s < 3.0 && still_sweeps < 2;
      if (!still && sweep % 5 != 0) continue;  // every 5th sweep is enough for the depths
      const Eigen::Isometry3d T_body_lidar = setup.extrinsics.T_body_lidar;
      std::vector<Eigen::Vector3d>* keep =
          still ? (still_sweeps == 0 ? &out.standstill_a : &out.standstill_b) : nullptr;
      for (std::size_t i = 0; i < cloud->points_lidar.size(); ++i) {
        const double t = cloud->t_start_s + cloud->time_offset_s[i];
        const Eigen::Vector3d p = sim::InterpolateBodyPose(state, t) * T_body_lidar *
                                  cloud->points_lidar[i].cast<double>();
        const double depth = canopy.RelativeRadius(p);
        if (!(depth <= kCanopyDepthMax)) continue;
        if (keep != nullptr) keep->push_back(p);
        if (sweep % 5 == 0) out.canopy_depth.push_back(std::min(depth, 1.0));
      }
      if (still) ++still_sweeps;
    }
  }
  return out;
}

// Gap fraction across the crowns of the middle tree row: horizontal rays across the row at
// random heights and offsets, stopped by leaves or not, against the Beer-Lambert transmission
// exp(-G LAD L) of each ray's own path L through every crown it crosses. Rays stopped by wood
// (branches, leaders) are left out: Beer-Lambert describes the leaves.
void GapFraction(const worlds::World& world, std::uint64_t seed, RealismReport* report) {
  const bool on = !world.crowns.empty();
  double passed = 0.0, expected = 0.0, path_sum = 0.0;
  int rays = 0;
  if (on) {
    const sim::EmbreeScene scene(world);
    worlds::Rng rng(seed ^ 0x6761705F66726163ull);
    const int row = world.config.rows / 2;
    std::vector<std::size_t> in_row;
    for (std::size_t i = 0; i < world.trees.size(); ++i) {
      if (world.trees[i].row == row) in_row.push_back(i);
    }
    for (std::uint32_t k = 0; k < 4000 && !in_row.empty(); ++k) {
      const worlds::Crown& c = world.crowns[in_row[rng.NextU64() % in_row.size()]];
      const Eigen::Vector3d o(c.bottom_m.x() + rng.Uniform(-0.3, 0.3), c.bottom_m.y() - 1.5,
                              c.bottom_m.z() + c.height_m * rng.Uniform(0.15, 0.85));
      const Eigen::Vector3d dir = Eigen::Vector3d::UnitY();
      double path = 0.0, t_out = 0.0;
      double extinction = 0.0;
      for (std::size_t i : in_row) {
        double t0 = 0.0, t1 = 0.0;
        if (worlds::CrownChord(world.crowns[i], o, dir, &t0, &t1) && t1 > 0.0) {
          path += t1 - std::max(0.0, t0);
          t_out = std::max(t_out, t1);
          extinction = world.crowns[i].g_function * world.crowns[i].lad_m2pm3;
        }
      }
      if (path <= 0.0) continue;
      const std::optional<sim::EmbreeScene::Hit> hit =
          scene.Intersect(o, dir, 0.0, t_out + 1e-3, 0.0, seed, k);
      if (hit && hit->surface != sim::EmbreeScene::Surface::kCanopy) continue;  // wood
      ++rays;
      passed += hit ? 0.0 : 1.0;
      expected += std::exp(-extinction * path);
      path_sum += path;
    }
  }
  const double n = std::max(1, rays);
  report->stats.push_back(
      {"foliage", "gap fraction across a tree row (horizontal rays)", 100.0 * passed / n, "%",
       FormatNumber(100.0 * expected / n, 1) + " % = mean exp(-G LAD L), mean L " +
           FormatNumber(path_sum / n, 2) + " m; ~10 % in dense apple crown parts",
       "Beer-Lambert (Monsi & Saeki 1953); transmission: apple orchard abstract "
       "(REALISM-FACTS Part 1 §1)",
       on});
}

void FoliageStats(const RunSamples& run, const worlds::World& world, RealismReport* report) {
  std::vector<double> depth = run.canopy_depth;
  RealismCurves& curves = report->curves;
  curves.canopy_depth_hist.assign(20, 0.0);
  for (double d : depth) {
    curves.canopy_depth_hist[std::min<std::size_t>(19, static_cast<std::size_t>(d * 20.0))] +=
        1.0 / static_cast<double>(std::max<std::size_t>(1, depth.size()));
  }
  const double inner = depth.empty()
                           ? 0.0
                           : static_cast<double>(std::count_if(depth.begin(), depth.end(),
                                                               [](double d) { return d < 0.8; })) /
                                 static_cast<double>(depth.size());
  report->stats.push_back({"foliage", "canopy returns inside 0.8 of the crown radius",
                           100.0 * inner, "%",
                           "throughout the crown: returns come from the whole foliage volume",
                           "Beer-Lambert turbid medium (Ross 1981); measured inner-crown fraction: "
                           "none found (REALISM-FACTS: UNSOURCED)"});
  report->stats.push_back({"foliage", "median relative depth r/R of canopy returns", Median(depth),
                           "", "< 1 (a shell gives ~0.99)", "as above"});
  const double nn = MedianNearestNeighbour(run.standstill_b, run.standstill_a, 0.25);
  report->stats.push_back(
      {"foliage", "scan-to-scan repeatability of canopy returns (standstill, median NN)",
       1000.0 * nn, "mm", "leaves flutter and beam footprints differ between sweeps: centimetres",
       "Tadrist et al. 2018 (J. R. Soc. Interface 15:20180010): leaf flutter dominates foliage "
       "motion "
       "at low wind; no distance figure"});
  (void)world;
}

void WindStats(const Scenario& scenario, const worlds::World& world, RealismReport* report) {
  const sim::WindModel wind(scenario.wind, world.trees, scenario.duration_s, scenario.seed);
  const bool on = !wind.calm() && !world.trees.empty();
  std::vector<double> f_hz;
  for (const sim::TreeSway& t : wind.trees()) f_hz.push_back(t.omega_radps / (2.0 * kPi));
  double rms_m = 0.0, max_m = 0.0;
  if (on) {
    sim::WindState state = sim::MakeWindState(wind);
    std::vector<double> disp;
    const int tree = static_cast<int>(world.trees.size() / 2);
    const double h = wind.trees()[static_cast<std::size_t>(tree)].crown_height_m;
    for (double t = 0.0; t < std::min(scenario.duration_s, 60.0); t += 0.01) {
      sim::AdvanceWind(wind, t, &state);
      disp.push_back(h * sim::TreeTiltRad(wind, state, tree, t).norm());
    }
    rms_m = std::sqrt(std::inner_product(disp.begin(), disp.end(), disp.begin(), 0.0) /
                      static_cast<double>(disp.size()));
    max_m = *std::max_element(disp.begin(), disp.end());
  }
  report->stats.push_back({"wind", "first sway mode of the trees (median)", Median(f_hz), "Hz",
                           "8-10 Hz resonance of upright cherry offshoots; 12-16 Hz shaking for "
                           "removal",
                           "UFO cherry harvest study (REALISM-FACTS Part 1 §3); whole-tree sway of "
                           "3-4 m fruit trees: none found",
                           true});
  report->stats.push_back({"wind", "damping ratio", scenario.wind.damping_ratio, "",
                           "0.08 to almost critical with a full crown",
                           "Moore & Maguire 2004, Trees 18:195", true});
  report->stats.push_back({"wind", "crown-centre sway, RMS (middle tree)", 1000.0 * rms_m, "mm",
                           "no orchard figure; cantilever physics at this wind", "sim/wind.h", on});
  report->stats.push_back(
      {"wind", "crown-centre sway, maximum", 1000.0 * max_m, "mm", "-", "sim/wind.h", on});
}

void TerrainStats(const Scenario& scenario,
                  const worlds::World& world,
                  const RunSamples& run,
                  RealismReport* report) {
  const worlds::TerrainConfig& t = scenario.world.terrain;
  const bool rough = t.roughness_gd_n0_m3 > 0.0;
  double measured = 0.0;
  if (rough) {
    worlds::WorldConfig smooth_config = scenario.world;
    smooth_config.terrain.roughness_gd_n0_m3 = 0.0;
    smooth_config.terrain.rut_depth_m = 0.0;
    const worlds::World smooth =
        worlds::GenerateWorld(smooth_config, scenario.route, scenario.seed);
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < world.terrain.z_m.size(); i += 7, ++n) {
      const double dz = world.terrain.z_m[i] - smooth.terrain.z_m[i];
      sum += dz * dz;
    }
    measured = std::sqrt(sum / static_cast<double>(std::max<std::size_t>(1, n)));
  }
  const double nyquist = 0.5 / t.resolution_m;
  report->stats.push_back(
      {"terrain", "micro-relief RMS height", 1000.0 * measured, "mm",
       FormatNumber(1000.0 * std::sqrt(worlds::Iso8608Variance(t.roughness_gd_n0_m3, nyquist)), 1) +
           " mm (ISO 8608 integral over the band)",
       "ISO 8608 (Gd(n0) = " + FormatNumber(t.roughness_gd_n0_m3 * 1e6, 0) + "e-6 m^3, w = 2)",
       rough});
  report->stats.push_back({"terrain", "tyre rut depth", 1000.0 * t.rut_depth_m, "mm",
                           "up to 100 mm", "OptiSurface, wheel tracks under controlled traffic",
                           t.rut_depth_m > 0.0});
  const std::vector<double>& a = run.vertical_accel_mps2;
  double var = 0.0;
  const double mean =
      a.empty() ? 0.0 : std::accumulate(a.begin(), a.end(), 0.0) / static_cast<double>(a.size());
  for (double v : a) var += (v - mean) * (v - mean);
  const double rms = a.empty() ? 0.0 : std::sqrt(var / static_cast<double>(a.size()));
  report->stats.push_back({"terrain", "IMU vertical vibration while driving (RMS, incl. noise)",
                           rms, "m/s^2",
                           "none found for a robot at 1-2 m/s on grass; EU whole-body action value "
                           "0.5 m/s^2 (seat, 8 h)",
                           "AgriEngineering 2025 7(3):56 (regulatory reference only)", true});
}

void GnssStats(const RunSamples& run, RealismReport* report) {
  const char* names[] = {"fixed", "float", "single", "none"};
  const fusion::GnssStatus states[] = {fusion::GnssStatus::kFixed, fusion::GnssStatus::kFloat,
                                       fusion::GnssStatus::kSingle, fusion::GnssStatus::kNone};
  const double n = static_cast<double>(std::max<std::size_t>(1, run.gnss.size()));
  for (int k = 0; k < 4; ++k) {
    std::vector<double> err;
    for (const sim::GnssTruth& g : run.gnss) {
      if (g.state == states[k]) err.push_back(g.error_enu_m.head<2>().norm());
    }
    report->stats.push_back({"gnss", std::string("epochs ") + names[k],
                             100.0 * static_cast<double>(err.size()) / n, "%",
                             k == 0 ? "86 % of epochs at the 8 mm level (RTK, moving harvester "
                                      "under canopy)"
                                    : "-",
                             k == 0 ? "Forests 2023 14(4):689" : "-", true});
    if (k < 3 && !err.empty()) {
      const std::string published = k == 0   ? "22.5 cm (95 %) near heavy tree cover"
                                    : k == 1 ? "0.7 m RMSE (GNSS-IMU under forest canopy)"
                                             : "4.2-9.3 m RMSE (single frequency, forest)";
      const std::string source = k == 0 ? "Polish RTK tractor study (REALISM-FACTS Part 2 §4)"
                                        : "Kaartinen et al. 2015, Forests 6:3218";
      report->stats.push_back({"gnss", std::string("horizontal error 95 % (") + names[k] + ")",
                               Percentile(err, 0.95), "m", published, source, true});
      report->curves.gnss_error_by_state.emplace_back(names[k], err);
      // Honesty of the reported covariance: actual RMS per horizontal axis over the reported sigma.
      double sum2 = 0.0;
      for (double e : err) sum2 += e * e;
      std::vector<double> reported;
      for (const auto& [status, sigma] : run.reported_sigma_h_m) {
        if (status == states[k]) reported.push_back(sigma);
      }
      const double rep = Median(reported);
      const double actual = std::sqrt(sum2 / static_cast<double>(err.size()) / 2.0);
      report->stats.push_back({"gnss", std::string("actual / reported sigma (") + names[k] + ")",
                               rep > 0.0 ? actual / rep : 0.0, "",
                               "> 1 under canopy: receivers under-report their error",
                               "Cateanu & Moroianu 2024, Sensors 24:6404 (2.03 m RMSE under "
                               "canopy); ratio itself: none found",
                               true});
    }
  }
}

void GnssFaultStats(const RunSamples& run, RealismReport* report) {
  // False fixes: episodes (rising edges of the flag) and their size; NLOS: tracked reflections.
  int episodes = 0, false_epochs = 0, nlos_epochs = 0;
  std::vector<double> size_m, nlos_m;
  bool previous = false;
  for (const sim::GnssTruth& g : run.gnss) {
    if (g.false_fix) {
      ++false_epochs;
      size_m.push_back(g.false_fix_offset_enu_m.head<2>().norm());
      if (!previous) ++episodes;
    }
    previous = g.false_fix;
    if (g.nlos_sats > 0) {
      ++nlos_epochs;
      nlos_m.push_back(g.nlos_error_enu_m.head<2>().norm());
    }
  }
  const bool any_false = episodes > 0;
  report->stats.push_back({"gnss", "wrong integer fixes reported as fixed (episodes)",
                           static_cast<double>(episodes), "", "rate per hour: none found",
                           "REALISM-FACTS Part 2 §4 (UNSOURCED)", true});
  report->stats.push_back({"gnss", "wrong-fix horizontal offset (median)", Median(size_m), "m",
                           "15-20 cm \"or more\" under canopy or obstruction",
                           "Aurora Navigation (vendor)", any_false});
  report->stats.push_back(
      {"gnss", "epochs with NLOS satellites",
       100.0 * nlos_epochs / std::max<double>(1.0, static_cast<double>(run.gnss.size())), "%", "-",
       "sim/gnss_errors.h (Groves 2013, ch. 10)", true});
  report->stats.push_back({"gnss", "NLOS horizontal error (95 %)", Percentile(nlos_m, 0.95), "m",
                           "30-85 cm RTK error spikes near tall crops",
                           "hgiron.com trade page (not peer-reviewed)", nlos_epochs > 0});
}

}  // namespace

RealismReport MeasureRealism(const Scenario& scenario_in, const RealismOptions& options) {
  Scenario scenario = scenario_in;
  scenario.duration_s = std::min(scenario.duration_s, options.duration_s);
  RealismReport report;
  report.scenario = scenario.name;
  report.seed = scenario.seed;
  report.duration_s = scenario.duration_s;
  const worlds::World world = worlds::GenerateWorld(scenario.world, scenario.route, scenario.seed);
  const RunSamples run = SimulateRun(scenario, world);
  GapFraction(world, scenario.seed, &report);
  FoliageStats(run, world, &report);
  WindStats(scenario, world, &report);
  TerrainStats(scenario, world, run, &report);
  GnssStats(run, &report);
  GnssFaultStats(run, &report);
  SensorStats(scenario, options, &report);
  return report;
}

}  // namespace harness
