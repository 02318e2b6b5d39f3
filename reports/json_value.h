// reports::JsonValue: an owned JSON value (nlohmann::ordered_json, an empty object by default)
// that a header can hold as a struct member with only nlohmann/json_fwd.hpp; the code that builds
// or reads the value includes nlohmann/json.hpp.
#pragma once

#include <memory>
#include <nlohmann/json_fwd.hpp>

namespace reports {

class JsonValue {
 public:
  JsonValue();  // {}
  JsonValue(const JsonValue& other);
  JsonValue(JsonValue&& other);
  JsonValue& operator=(const JsonValue& other);
  JsonValue& operator=(JsonValue&& other) noexcept;
  ~JsonValue();

  nlohmann::ordered_json& json() { return *value_; }
  const nlohmann::ordered_json& json() const { return *value_; }

 private:
  std::unique_ptr<nlohmann::ordered_json> value_;  // never null
};

}  // namespace reports
