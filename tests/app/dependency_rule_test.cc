// Checks the dependency rule of DESIGN.md on the sources: fusion/ and worlds/ include no
// simulator, rendering, I/O-format or CLI library, and none of the modules above them
// (fusion/ not even worlds/); feed/ (the message stream and the feeder) no simulator and no
// dataset format.
#include <gtest/gtest.h>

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

// The feeder and the message stream serve a replay of a recording as well as the simulation loop:
// no simulator, no dataset format, nothing of the harness above them.
TEST(DependencyRule, FeedNeedsNoSimulatorAndNoDatasetFormat) {
  ExpectNoForbiddenIncludes(
      "feed", {"mujoco", "embree", "GL/", "osmesa", "rosbag", "ros/", "sensor_msgs", "yaml-cpp/",
               "app/", "harness/", "sim/", "datasets/", "worlds/generate"});
}

}  // namespace
