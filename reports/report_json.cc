// report.json writer and reader (schema glio.report/1), both derived from the one declaration of
// the keys in reports/report_schema.h.
#include "reports/report_json.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/input_error.h"
#include "reports/report_schema.h"
#include "reports/tum_io.h"

namespace reports {

using Json = nlohmann::ordered_json;

namespace {

// Non-finite numbers have no JSON form: they are written as null.
Json Num(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

// Builds the JSON of a report struct: VisitFields(value, writer); writer.Take(). Keys are
// written in declaration order; Presence matters only for kOmitWhenEmpty.
class JsonWriteVisitor {
 public:
  JsonWriteVisitor() { stack_.emplace_back(); }
  Json Take() { return std::move(stack_.back()); }

  void Number(const char* name, double* field, Presence = {}) { Top()[name] = Num(*field); }
  void Number(const char* name, std::optional<double>* field, Presence = {}) {
    Top()[name] = *field ? Num(**field) : Json(nullptr);
  }
  template <class T>
  void Count(const char* name, T* field, Presence = {}) {
    Top()[name] = *field;
  }
  void Flag(const char* name, bool* field, Presence = {}) { Top()[name] = *field; }
  void Text(const char* name, std::string* field, Presence presence = {}) {
    if (presence.omit_empty && field->empty()) return;
    Top()[name] = *field;
  }
  void Constant(const char* name, std::string* field, const char*) { Top()[name] = *field; }
  void Numbers(const char* name, std::vector<double>* field) {
    Json list = Json::array();
    for (const double v : *field) list.push_back(Num(v));
    Top()[name] = std::move(list);
  }
  void Raw(const char* name, JsonValue* field) { Top()[name] = field->json(); }

  template <class F>
  void Section(const char* name, F&& visit) {
    Section(name, Presence{}, visit);
  }
  template <class F>
  void Section(const char* name, Presence, F&& visit) {
    stack_.emplace_back();
    visit();
    Set(name, Pop());
  }
  template <class T, class F>
  void Optional(const char* name, std::optional<T>* field, F&& visit) {
    if (!*field) return;
    Section(name, [&] { visit(**field); });
  }

  template <class Elem, class F>
  void List(const char* name, std::vector<Elem>* list, F&& visit) {
    List(name, list, Presence{}, visit);
  }
  template <class Elem, class F>
  void List(const char* name, std::vector<Elem>* list, Presence, F&& visit) {
    Json array = Json::array();
    for (Elem& element : *list) {
      stack_.emplace_back();
      visit(element);
      array.push_back(Pop());
    }
    Set(name, std::move(array));
  }

  template <class Elem, class F>
  void ByMode(const char* name, std::vector<std::pair<std::string, Elem>>* map, F&& visit) {
    Json object = Json::object();
    for (auto& [mode, element] : *map) {
      stack_.emplace_back();
      visit(element);
      object[mode] = Pop();
    }
    Set(name, std::move(object));
  }

 private:
  Json& Top() { return stack_.back(); }
  Json Pop() {
    Json value = std::move(stack_.back());
    stack_.pop_back();
    return value;
  }
  void Set(const char* name, Json value) { Top()[name] = std::move(value); }

  std::vector<Json> stack_;
};

// Reads a report struct from JSON: VisitFields(value, reader). A missing or mistyped key throws
// glio::InputError "<where>: key '<path>': expected <what>" (exit code 2).
class JsonReadVisitor {
 public:
  JsonReadVisitor(const Json& root, std::string where) : where_(std::move(where)) {
    frames_.push_back({&root, ""});
  }

  void Number(const char* name, double* field, Presence presence = {}) {
    const Json* v = Find(name, presence);
    if (v == nullptr) return;
    if (v->is_null()) {
      *field = std::numeric_limits<double>::quiet_NaN();
      return;
    }
    if (!v->is_number()) Fail(name, "a number");
    *field = v->get<double>();
  }
  void Number(const char* name, std::optional<double>* field, Presence presence = {}) {
    const Json* v = Find(name, presence);
    if (v == nullptr) return;
    if (v->is_null()) {
      *field = std::nullopt;
      return;
    }
    if (!v->is_number()) Fail(name, "a number or null");
    *field = v->get<double>();
  }
  template <class T>
  void Count(const char* name, T* field, Presence presence = {}) {
    const Json* v = Find(name, presence);
    if (v == nullptr) return;
    if (!v->is_number_integer()) Fail(name, "an integer");
    *field = v->get<T>();
  }
  void Flag(const char* name, bool* field, Presence presence = {}) {
    const Json* v = Find(name, presence);
    if (v == nullptr) return;
    if (!v->is_boolean()) Fail(name, "true or false");
    *field = v->get<bool>();
  }
  void Text(const char* name, std::string* field, Presence presence = {}) {
    const Json* v = Find(name, presence);
    if (v == nullptr) return;
    if (!v->is_string()) Fail(name, "a string");
    *field = v->get<std::string>();
  }
  void Constant(const char* name, std::string* field, const char* value) {
    Text(name, field);
    if (*field != value) {
      throw glio::InputError(fmt::format("{}: key '{}{}': expected \"{}\", got \"{}\"", where_,
                                         Prefix(), name, value, *field));
    }
  }
  void Numbers(const char* name, std::vector<double>* field) {
    const Json& v = At(name);
    if (!v.is_array()) Fail(name, "a list of numbers");
    std::vector<double> values;
    for (const Json& e : v) {
      if (!e.is_number()) Fail(name, "a list of numbers");
      values.push_back(e.get<double>());
    }
    *field = std::move(values);
  }
  void Raw(const char* name, JsonValue* field) { field->json() = At(name); }

  // A section that is not an object reads as one without keys: its first key is then missing.
  template <class F>
  void Section(const char* name, F&& visit) {
    Section(name, Presence{}, visit);
  }
  template <class F>
  void Section(const char* name, Presence presence, F&& visit) {
    const Json* v = Find(name, presence);
    if (v == nullptr) return;
    frames_.push_back({v, Prefix() + name + "."});
    visit();
    frames_.pop_back();
  }
  template <class T, class F>
  void Optional(const char* name, std::optional<T>* field, F&& visit) {
    const Json* v = Find(name, kOmitWhenEmpty);
    if (v == nullptr) return;
    frames_.push_back({v, Prefix() + name + "."});
    visit(field->emplace());
    frames_.pop_back();
  }

  template <class Elem, class F>
  void List(const char* name, std::vector<Elem>* list, F&& visit) {
    List(name, list, Presence{}, visit);
  }
  template <class Elem, class F>
  void List(const char* name, std::vector<Elem>* list, Presence presence, F&& visit) {
    const Json* v = Find(name, presence);
    if (v == nullptr) return;
    if (!v->is_array()) Fail(name, "a list");
    std::vector<Elem> elements;
    for (const Json& e : *v) {
      frames_.push_back({&e, Prefix() + name + "[]."});
      visit(elements.emplace_back());
      frames_.pop_back();
    }
    *list = std::move(elements);
  }

  // ordered_json keeps the modes in the order the writer put them.
  template <class Elem, class F>
  void ByMode(const char* name, std::vector<std::pair<std::string, Elem>>* map, F&& visit) {
    const Json& v = At(name);
    if (!v.is_object()) Fail(name, "a map of mode to report");
    std::vector<std::pair<std::string, Elem>> elements;
    for (const auto& [mode, value] : v.items()) {
      frames_.push_back({&value, Prefix() + name + "." + mode + "."});
      std::pair<std::string, Elem>& element = elements.emplace_back();
      element.first = mode;
      visit(element.second);
      frames_.pop_back();
    }
    *map = std::move(elements);
  }

 private:
  struct Frame {
    const Json* json;
    std::string prefix;  // key path of this object, "runs.glio." ("" at the top)
  };

  const std::string& Prefix() const { return frames_.back().prefix; }

  [[noreturn]] void Fail(const char* name, const char* expected) const {
    throw glio::InputError(
        fmt::format("{}: key '{}{}': expected {}", where_, Prefix(), name, expected));
  }

  const Json& At(const char* name) const {
    const Json& object = *frames_.back().json;
    if (!object.is_object() || !object.contains(name)) Fail(name, "a value (key is missing)");
    return object.at(name);
  }

  // The key's value, or nullptr when the report predates it (Presence).
  const Json* Find(const char* name, Presence presence) const {
    const char* since = presence.omit_empty ? name : presence.since;
    if (since != nullptr && !frames_.back().json->contains(since)) return nullptr;
    return &At(name);
  }

  std::string where_;
  std::vector<Frame> frames_;
};

// The JSON of any report struct. VisitFields takes its struct by non-const reference, so the
// writer walks a copy.
template <class T>
Json WriteJson(const T& value) {
  T copy = value;
  JsonWriteVisitor writer;
  VisitFields(copy, writer);
  return writer.Take();
}

}  // namespace

const ModeReport* RunReport::Find(const std::string& mode) const {
  for (const auto& [name, report] : runs) {
    if (name == mode) return &report;
  }
  return nullptr;
}

Json ToJson(const Stats& s) { return WriteJson(s); }
Json ToJson(const AteBlock& b) { return WriteJson(b); }
Json ToJson(const RpeBlock& b) { return WriteJson(b); }
Json ToJson(const KittiBlock& b) { return WriteJson(b); }
Json ToJson(const AlignmentBlock& b) { return WriteJson(b); }
Json ToJson(const ModeReport& m) { return WriteJson(m); }
Json ToJson(const RunReport& r) { return WriteJson(r); }

RunReport RunReportFromJson(const Json& j, const std::string& where) {
  RunReport r;
  JsonReadVisitor reader(j, where);
  VisitFields(r, reader);
  return r;
}

std::string FormatRunReport(const RunReport& report) { return ToJson(report).dump(2) + "\n"; }

void WriteRunReport(const std::string& path, const RunReport& report) {
  WriteFileAtomic(path, FormatRunReport(report));
}

RunReport ReadRunReport(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw glio::InputError(fmt::format("{}: cannot open file", path));
  std::stringstream buffer;
  buffer << file.rdbuf();
  Json j;
  try {
    j = Json::parse(buffer.str());
  } catch (const nlohmann::json::parse_error& e) {
    throw glio::InputError(fmt::format("{}: not valid JSON ({})", path, e.what()));
  }
  return RunReportFromJson(j, path);
}

}  // namespace reports
