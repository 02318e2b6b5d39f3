#include "reports/json_value.h"

#include <nlohmann/json.hpp>
#include <utility>

namespace reports {

JsonValue::JsonValue()
    : value_(std::make_unique<nlohmann::ordered_json>(nlohmann::ordered_json::object())) {}
JsonValue::JsonValue(const JsonValue& other)
    : value_(std::make_unique<nlohmann::ordered_json>(*other.value_)) {}
// The moved-from value stays valid: its pointer is swapped for this one's (an empty object).
JsonValue::JsonValue(JsonValue&& other) : JsonValue() { value_.swap(other.value_); }
JsonValue& JsonValue::operator=(const JsonValue& other) {
  *value_ = *other.value_;
  return *this;
}
JsonValue& JsonValue::operator=(JsonValue&& other) noexcept {
  value_.swap(other.value_);
  return *this;
}
JsonValue::~JsonValue() = default;

}  // namespace reports
