// Checks the dependency rule of DESIGN.md on the sources: every module includes only the modules
// below it; fusion/ and worlds/ include no simulator, rendering, I/O-format or CLI library (fusion/
// not even worlds/); feed/ (the message stream and the feeder) no simulator and no dataset format;
// replay/ (a recording through the core) no simulator and nothing of the harness above it; the
// outside libraries of one module (MuJoCo, the ROS formats, CLI11) stay in it.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

// #include targets (the text between <> or "") of one source file, with their line numbers.
std::vector<std::pair<int, std::string>> Includes(const std::filesystem::path& file) {
  std::vector<std::pair<int, std::string>> includes;
  std::ifstream in(file);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::size_t hash = line.find_first_not_of(" \t");
    if (hash == std::string::npos || line[hash] != '#') continue;
    const std::size_t word = line.find_first_not_of(" \t", hash + 1);
    if (word == std::string::npos || line.compare(word, 7, "include") != 0) continue;
    const std::size_t open = line.find_first_of("<\"", word + 7);
    if (open == std::string::npos) continue;
    const std::size_t close = line.find_first_of(">\"", open + 1);
    includes.emplace_back(number, line.substr(open + 1, close - open - 1));
  }
  return includes;
}

void ExpectNoForbiddenIncludes(const std::string& module,
                               const std::vector<std::string>& forbidden_prefixes) {
  const std::filesystem::path dir = std::filesystem::path(GLIO_SOURCE_DIR) / module;
  int files = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".h" && ext != ".cc" && ext != ".hpp" && ext != ".cpp") continue;
    ++files;
    for (const auto& [line, target] : Includes(entry.path())) {
      for (const std::string& prefix : forbidden_prefixes) {
        EXPECT_NE(target.compare(0, prefix.size(), prefix), 0)
            << entry.path().lexically_relative(GLIO_SOURCE_DIR).string() << ":" << line
            << " includes <" << target << ">: " << module << "/ must not depend on '" << prefix
            << "' (DESIGN.md, dependency rule)";
      }
    }
  }
  EXPECT_GT(files, 0) << module << "/ has no sources";
}

// Libraries neither fusion/ nor worlds/ may use: simulation, rendering, formats, CLI, logging.
const std::vector<std::string> kExternal = {
    "mujoco", "embree", "GL/",    "GLES",     "EGL/",        "osmesa",  "yaml-cpp/", "nlohmann/",
    "json",   "CLI/",   "rosbag", "ros/",     "sensor_msgs", "spdlog",  "fmt/",      "png.h",
    "stb/",   "boost/", "app/",   "harness/", "sim/",        "reports/"};

// The project's modules, bottom to top (DESIGN.md): each may include only the modules listed as
// below it. fusion/'s message types (types.h, extrinsics.h: the header-only glio_fusion_types)
// are open to the simulator and the data modules; the core itself only to harness/ and app/.
const std::vector<std::string> kModules = {"common",  "fusion",  "worlds", "sim",
                                           "reports", "metrics", "feed",   "datasets",
                                           "replay",  "harness", "app"};
const std::vector<std::pair<std::string, std::vector<std::string>>> kAllowed = {
    {"common", {}},
    {"fusion", {"common/"}},
    {"worlds", {"common/"}},
    {"sim",
     {"common/", "worlds/", "fusion/types.h", "fusion/extrinsics.h", "feed/sensor_message.h"}},
    {"reports", {"common/", "worlds/"}},
    {"metrics", {"common/", "worlds/", "reports/", "fusion/types.h", "fusion/extrinsics.h"}},
    {"feed", {"common/", "fusion/", "reports/", "metrics/"}},
    {"datasets",
     {"common/", "reports/", "fusion/types.h", "fusion/extrinsics.h", "feed/sensor_message.h"}},
    {"replay", {"common/", "fusion/", "reports/", "metrics/", "feed/", "datasets/"}},
    {"harness",
     {"common/", "fusion/", "worlds/", "sim/", "reports/", "metrics/", "feed/", "datasets/",
      "replay/"}},
    {"app",
     {"common/", "fusion/", "worlds/", "sim/", "reports/", "metrics/", "feed/", "datasets/",
      "replay/", "harness/"}},
};

// Outside libraries that belong to one module: the simulator's physics and rendering, the ROS
// formats of the datasets, the CLI of app.
const std::vector<std::pair<std::string, std::vector<std::string>>> kOwnedExternals = {
    {"sim", {"mujoco/", "embree3/", "GL/", "EGL/"}},
    {"datasets",
     {"rosbag/", "ros/", "sensor_msgs/", "nav_msgs/", "geometry_msgs/", "tf2_msgs/", "std_msgs/",
      "lz4frame.h", "zstd.h"}},
    {"app", {"CLI/"}},
};

TEST(DependencyRule, FusionIncludesOnlyMathAndItself) {
  std::vector<std::string> forbidden = kExternal;
  forbidden.push_back("worlds/");
  ExpectNoForbiddenIncludes("fusion", forbidden);
}

TEST(DependencyRule, WorldsIsPureGeometry) {
  std::vector<std::string> forbidden = kExternal;
  forbidden.push_back("fusion/");
  ExpectNoForbiddenIncludes("worlds", forbidden);
}

// Whether `target` (an #include path) is one of the project's headers, and of which module.
std::string ModuleOf(const std::string& target) {
  for (const std::string& m : kModules) {
    if (target.compare(0, m.size() + 1, m + "/") == 0) return m;
  }
  return "";
}

TEST(DependencyRule, EveryModuleIncludesOnlyTheModulesBelowIt) {
  for (const auto& [module, allowed] : kAllowed) {
    const std::filesystem::path dir = std::filesystem::path(GLIO_SOURCE_DIR) / module;
    ASSERT_TRUE(std::filesystem::is_directory(dir)) << module << "/ is missing";
    for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
      const std::string ext = entry.path().extension().string();
      if (ext != ".h" && ext != ".cc") continue;
      for (const auto& [line, target] : Includes(entry.path())) {
        const std::string other = ModuleOf(target);
        if (other.empty() || other == module) continue;
        bool ok = false;
        for (const std::string& prefix : allowed) {
          ok = ok || target.compare(0, prefix.size(), prefix) == 0;
        }
        EXPECT_TRUE(ok) << entry.path().lexically_relative(GLIO_SOURCE_DIR).string() << ":" << line
                        << " includes \"" << target << "\": " << module
                        << "/ may include only the modules below it (DESIGN.md, dependency rule)";
      }
    }
  }
}

TEST(DependencyRule, OutsideLibrariesStayInTheirModule) {
  for (const std::string& module : kModules) {
    std::vector<std::string> forbidden;
    for (const auto& [owner, prefixes] : kOwnedExternals) {
      if (owner != module) forbidden.insert(forbidden.end(), prefixes.begin(), prefixes.end());
    }
    ExpectNoForbiddenIncludes(module, forbidden);
  }
}

// The rule is only as good as its module list: every top-level folder with C++ sources outside
// tests/ and the build trees must be in it.
TEST(DependencyRule, CoversEveryModule) {
  for (const auto& entry : std::filesystem::directory_iterator(GLIO_SOURCE_DIR)) {
    if (!entry.is_directory()) continue;
    const std::string name = entry.path().filename().string();
    if (name == "tests" || name.rfind("build", 0) == 0 || name[0] == '.') continue;
    bool has_sources = false;
    for (const auto& f : std::filesystem::directory_iterator(entry.path())) {
      const std::string ext = f.path().extension().string();
      has_sources = has_sources || ext == ".h" || ext == ".cc";
    }
    if (!has_sources) continue;
    EXPECT_NE(std::find(kModules.begin(), kModules.end(), name), kModules.end())
        << name << "/ has C++ sources but no place in the dependency rule's module list";
  }
}

// The feeder and the message stream serve a replay of a recording as well as the simulation loop:
// no simulator, no dataset format, nothing of the harness above them.
TEST(DependencyRule, FeedNeedsNoSimulatorAndNoDatasetFormat) {
  ExpectNoForbiddenIncludes(
      "feed", {"mujoco", "embree", "GL/", "osmesa", "rosbag", "ros/", "sensor_msgs", "yaml-cpp/",
               "app/", "harness/", "sim/", "datasets/", "worlds/generate"});
}

// A replay runs the core on a recording, real or simulated: no simulator (physics, rays,
// rendering) and nothing of the harness or the CLI above it.
TEST(DependencyRule, ReplayNeedsNoSimulator) {
  ExpectNoForbiddenIncludes("replay", {"mujoco", "embree", "GL/", "EGL/", "osmesa", "app/",
                                       "harness/", "sim/", "worlds/generate", "CLI/"});
}

}  // namespace
