// Loading scenarios: YAML file (or the embedded scenarios/quick.yaml) -> --set overrides ->
// --seed -> every module's Validate(). Bad input throws glio::InputError with one line naming the
// file and line (or the --set/--seed option), the key, and what was expected.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/input_error.h"
#include "harness/scenario.h"

namespace harness {

// Loads the scenario at `path_or_empty` (empty: the embedded quick.yaml), applies each
// "key.path=value" of `sets` in order, then `seed`, and validates the result.
Scenario LoadScenario(const std::string& path_or_empty,
                      const std::vector<std::string>& sets,
                      std::optional<std::uint64_t> seed);

// The same from YAML text; `source` names it in messages, `default_name` is the name used when
// the text has no `name:` key.
Scenario LoadScenarioText(const std::string& yaml_text,
                          const std::string& source,
                          const std::string& default_name,
                          const std::vector<std::string>& sets,
                          std::optional<std::uint64_t> seed);

// The fully merged scenario as YAML; loading it again gives the same scenario.
std::string ScenarioToYaml(const Scenario& scenario);

// One paragraph for people: the orchard, the route, the sensors, the modes.
std::string ScenarioSummary(const Scenario& scenario);

// Every scenario key path ("world.rows", "gnss.outages.N.duration_s", ...).
std::vector<std::string> ScenarioKeys();

// The value of a --seed option; throws glio::InputError naming --seed if it is not an unsigned
// integer.
std::uint64_t ParseSeedOption(const std::string& text);

// The text of scenarios/quick.yaml, compiled in at build time.
const char* EmbeddedQuickYaml();

}  // namespace harness
