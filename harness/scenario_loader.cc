// Scenario loading: YAML -> Scenario through the VisitFields visitors, overrides, validation.
#include "harness/scenario_loader.h"

#include <fmt/format.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "harness/scenario_scalars.h"
#include "harness/scenario_visitors.h"

namespace harness {
namespace {

// Records where a document starts; ignores everything else.
class DocumentStarts : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark& mark) override { line = mark.line + 1; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&,
                const std::string&,
                YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&,
                       const std::string&,
                       YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&,
                  const std::string&,
                  YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
  int line = 0;
};

// The 1-based line where a second YAML document starts, 0 when there is none.
int SecondDocumentLine(const std::string& text) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentStarts first, second;
  if (!parser.HandleNextDocument(first)) return 0;
  if (!parser.HandleNextDocument(second)) return 0;
  return std::max(1, second.line);
}

std::string ReadFile(const std::string& path) {
  std::error_code ec;
  const std::filesystem::path file(path);
  if (!std::filesystem::exists(file, ec)) {
    throw glio::InputError(path + ": cannot read scenario: no such file");
  }
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw glio::InputError(path + ": cannot read scenario: not a regular file");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in.is_open())
    throw glio::InputError(path + ": cannot read scenario: cannot open (permissions?)");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw glio::InputError(path + ": cannot read scenario: read failed");
  return text.str();
}

// The key path a validation message starts with ("gnss.outages: ..." -> "gnss.outages").
std::string LeadingKey(const std::string& message) {
  std::size_t end = 0;
  while (end < message.size() && (std::isalnum(static_cast<unsigned char>(message[end])) ||
                                  message[end] == '_' || message[end] == '.')) {
    ++end;
  }
  std::string key = message.substr(0, end);
  while (!key.empty() && key.back() == '.') key.pop_back();
  return key;
}

// Where the value behind a validation message came from: a --set of that key (or of a key
// below it) if there was one, else the key's line in the file, else the file.
std::string Locate(const std::string& message,
                   const KeyOrigins& origins,
                   const std::string& source) {
  std::string key = LeadingKey(message);
  if (key.empty()) return source;
  for (const auto& [path, origin] : origins) {
    const bool below = path == key || path.compare(0, key.size() + 1, key + ".") == 0;
    if (below && origin.compare(0, 2, "--") == 0) return origin;
  }
  while (!key.empty()) {
    const auto it = origins.find(key);
    if (it != origins.end()) return it->second;
    const std::size_t dot = key.rfind('.');
    key = dot == std::string::npos ? std::string() : key.substr(0, dot);
  }
  return source;
}

void Append(std::vector<std::string>* errors, const std::vector<std::string>& more) {
  errors->insert(errors->end(), more.begin(), more.end());
}

// The scenario's name names its run folder (runs/<name>): a name, never a path.
constexpr std::size_t kMaxNameChars = 100;
// Scans after the calibration a run must at least last (assumption: ten give an se3 alignment
// of >= 3 poses with margin for the scans the first keyframe and a late first fix take).
constexpr int kScansToScore = 10;

std::string ValidateName(const std::string& name) {
  if (name.empty()) return "name must not be empty";
  if (name.size() > kMaxNameChars) {
    return "name must be at most " + std::to_string(kMaxNameChars) + " characters (got " +
           std::to_string(name.size()) + ")";
  }
  for (char c : name) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) return "name must not contain control characters";
    if (c == '/' || c == '\\') {
      return "name must be a name, not a path (no '/' or '\\'), got '" + name + "'";
    }
  }
  if (name == "." || name.find("..") != std::string::npos) {
    return "name must be a name, not a path (no '.' alone, no '..'), got '" + name + "'";
  }
  return "";
}

std::vector<std::string> ValidateRun(const Scenario& s) {
  std::vector<std::string> errors;
  const std::string name_error = ValidateName(s.name);
  if (!name_error.empty()) errors.push_back(name_error);
  // The core gives its first pose after the static IMU calibration and needs a few scans more
  // for the three poses an se3 alignment takes: a shorter run has nothing to score.
  const double min_duration_s = s.fusion.imu.calibration_s + kScansToScore / s.lidar.rate_hz;
  if (!(s.duration_s >= min_duration_s)) {
    errors.push_back(fmt::format(
        "duration_s must be at least fusion.imu_calibration_s + {} LiDAR periods = {} s (the "
        "static calibration, then scans to score), got {}",
        kScansToScore, FormatDouble(min_duration_s), FormatDouble(s.duration_s)));
  }
  if (s.modes.empty()) errors.push_back("run.modes must name at least one of glio|lio|lo");
  for (std::size_t i = 0; i < s.modes.size(); ++i) {
    if (std::count(s.modes.begin(), s.modes.end(), s.modes[i]) > 1) {
      errors.push_back("run.modes lists '" + s.modes[i] + "' twice");
      break;
    }
  }
  return errors;
}

void ValidateScenario(const Scenario& s, const KeyOrigins& origins) {
  std::vector<std::string> errors;
  Append(&errors, worlds::Validate(s.world));
  Append(&errors, worlds::Validate(s.route, s.world));
  Append(&errors, sim::Validate(s.robot));
  Append(&errors, sim::Validate(s.lidar));
  Append(&errors, sim::Validate(s.imu));
  Append(&errors, sim::Validate(s.gnss, s.duration_s));
  Append(&errors, sim::Validate(s.wind));
  Append(&errors, fusion::Validate(s.fusion));
  Append(&errors, Validate(s.faults, s.duration_s));
  Append(&errors, ValidateRun(s));
  if (!errors.empty())
    throw glio::InputError(Locate(errors.front(), origins, s.source) + ": " + errors.front());
}

}  // namespace

Scenario LoadScenarioText(const std::string& yaml_text,
                          const std::string& source,
                          const std::string& default_name,
                          const std::vector<std::string>& sets,
                          std::optional<std::uint64_t> seed) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
    // A scenario is exactly one document. YAML::LoadAll is not used: yaml-cpp 0.7 loops forever
    // on a stray top-level ',' (found by tests/fuzz/fuzz_scenario); two parser steps suffice.
    const int second_line = SecondDocumentLine(yaml_text);
    if (second_line > 0) {
      throw glio::InputError(source + ":" + std::to_string(second_line) +
                             ": a scenario is one YAML document, found a second one (a '---' line "
                             "or text after the first document); merge it into the first or split "
                             "the file");
    }
  } catch (const YAML::ParserException& e) {
    throw glio::InputError(source + ":" + std::to_string(e.mark.line + 1) +
                           ": YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw glio::InputError(source + ": YAML error: " + e.msg);
  }
  if (!root.IsNull() && !root.IsMap()) {
    throw glio::InputError(
        source + ":" + std::to_string(root.Mark().line + 1) +
        ": expected a map of scenario keys (name, seed, world, ...) at the top level");
  }

  Scenario scenario;
  scenario.name = default_name;
  scenario.source = source;
  KeyOrigins origins;
  try {
    YamlReadVisitor reader(root, source, &origins);
    VisitFields(scenario, reader);
    reader.Finish();
  } catch (const YAML::Exception& e) {
    throw glio::InputError(source + ": YAML error: " + e.msg);
  }

  const std::vector<std::string> keys = ScenarioKeys();
  for (const std::string& assignment : sets) {
    SetVisitor setter(assignment, &origins);
    VisitFields(scenario, setter);
    setter.Finish(keys);
  }
  if (seed) {
    scenario.seed = *seed;
    origins["seed"] = "--seed";
  }
  ValidateScenario(scenario, origins);
  return scenario;
}

Scenario LoadScenario(const std::string& path_or_empty,
                      const std::vector<std::string>& sets,
                      std::optional<std::uint64_t> seed) {
  if (path_or_empty.empty()) {
    return LoadScenarioText(EmbeddedQuickYaml(), "<embedded quick.yaml>", "quick", sets, seed);
  }
  const std::string text = ReadFile(path_or_empty);
  return LoadScenarioText(text, path_or_empty, std::filesystem::path(path_or_empty).stem().string(),
                          sets, seed);
}

std::string ScenarioToYaml(const Scenario& scenario) {
  Scenario copy = scenario;  // VisitFields takes the struct by non-const reference
  YAML::Emitter out;
  out.SetIndent(2);
  out << YAML::BeginMap;
  YamlPrintVisitor printer(&out);
  VisitFields(copy, printer);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

std::string ScenarioSummary(const Scenario& s) {
  std::ostringstream text;
  const std::size_t outages = s.gnss.outages.size();
  text << "Scenario '" << s.name << "' (" << s.source << ", seed " << s.seed << ", "
       << FormatDouble(s.duration_s) << " s): an orchard of " << s.world.rows << " rows x "
       << FormatDouble(s.world.row_length_m) << " m, " << FormatDouble(s.world.row_spacing_m)
       << " m apart, trees every " << FormatDouble(s.world.tree_spacing_m) << " m (canopy porosity "
       << FormatDouble(s.world.canopy_porosity) << ", terrain bumps "
       << FormatDouble(s.world.terrain.amplitude_m) << " m); the robot drives a " << s.route.route
       << " route from lane " << s.route.start_row << " at " << FormatDouble(s.route.speed_mps)
       << " m/s; LiDAR " << s.lidar.preset << " at " << FormatDouble(s.lidar.rate_hz)
       << " Hz, IMU at " << FormatDouble(s.imu.rate_hz) << " Hz, GNSS at "
       << FormatDouble(s.gnss.rate_hz) << " Hz with " << outages << " scheduled outage"
       << (outages == 1 ? "" : "s") << "; fusion modes: " << JoinNames(s.modes) << ".";
  return text.str();
}

std::vector<std::string> ScenarioKeys() {
  Scenario scenario;
  KeyListVisitor lister;
  VisitFields(scenario, lister);
  return lister.keys();
}

std::uint64_t ParseSeedOption(const std::string& text) {
  std::uint64_t seed = 0;
  const std::string error = ParseUint64(text, &seed);
  if (!error.empty()) throw glio::InputError("--seed: " + error);
  return seed;
}

}  // namespace harness
