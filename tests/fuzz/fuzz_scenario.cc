// libFuzzer target: the scenario loader with --set overrides. Input: YAML text, then '\0' and
// up to eight '\n'-separated "key=value" overrides. Properties: bad input is one glio::InputError
// (exit 2) whose one-line form has no newline; a scenario that loads prints as YAML that loads
// back to the same YAML.
#include <cstdint>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "common/input_error.h"
#include "harness/scenario_loader.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 64 * 1024) return 0;  // the loader is line-based; long inputs only slow it down
  const std::vector<std::string> parts = glio_fuzz::Split(data, size, 2);
  std::vector<std::string> sets;
  if (parts.size() > 1) {
    std::istringstream lines(parts[1]);
    std::string line;
    while (std::getline(lines, line) && sets.size() < 8) sets.push_back(line);
  }
  harness::Scenario scenario;
  try {
    scenario = harness::LoadScenarioText(parts[0], "fuzz.yaml", "fuzz", sets, std::nullopt);
  } catch (const glio::InputError& e) {
    GLIO_FUZZ_CHECK(e.exit_code() == 2);
    GLIO_FUZZ_CHECK(glio::OneLine(e.what()).find('\n') == std::string::npos);
    return 0;
  }
  const std::string printed = harness::ScenarioToYaml(scenario);
  harness::Scenario again;
  try {
    again = harness::LoadScenarioText(printed, "printed.yaml", "x", {}, std::nullopt);
  } catch (const glio::InputError& e) {
    std::fprintf(stderr, "printed scenario does not load: %s\n%s\n", e.what(), printed.c_str());
    GLIO_FUZZ_CHECK(false);
  }
  GLIO_FUZZ_CHECK(harness::ScenarioToYaml(again) == printed);
  return 0;
}
