// The visitors that give every config struct's VisitFields (protocol: worlds/world_config.h)
// its scenario behaviour: read from YAML with line numbers, override one key from --set, print
// as YAML, and list the key paths (for "did you mean" suggestions). Ranges are checked on read
// and on --set; unknown and duplicate keys are errors, never ignored.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <initializer_list>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/input_error.h"
#include "harness/scenario_scalars.h"

namespace harness {

// Where each key's value came from ("scenarios/x.yaml:12", "--set world.rows=4"), by key path.
using KeyOrigins = std::map<std::string, std::string>;

// Reads a YAML map into a config struct: VisitFields(config, reader); reader.Finish().
class YamlReadVisitor {
 public:
  YamlReadVisitor(const YAML::Node& root, std::string source, KeyOrigins* origins);

  // Fails on the unknown or duplicate keys of the top level (nested levels are checked as they
  // close).
  void Finish();

  template <class T, class L, class H>
  void Value(const char* name, T* field, L min, H max) {
    const std::optional<YAML::Node> node = Take(name);
    if (!node) return;
    const std::string error =
        ParseNumber(ScalarText(*node, name), static_cast<T>(min), static_cast<T>(max), field);
    if (!error.empty()) Fail(*node, name, error);
  }

  void Flag(const char* name, bool* field);
  void Text(const char* name, std::string* field);
  void Choice(const char* name, std::string* field, std::initializer_list<const char*> options);

  template <class E>
  void Choice(const char* name,
              E* field,
              std::initializer_list<std::pair<const char*, E>> options) {
    const std::optional<YAML::Node> node = Take(name);
    if (!node) return;
    const std::string text = ScalarText(*node, name);
    std::vector<std::string> names;
    for (const auto& [option, value] : options) {
      if (text == option) {
        *field = value;
        return;
      }
      names.emplace_back(option);
    }
    Fail(*node, name, ExpectedOneOf(names, text));
  }

  void ChoiceList(const char* name,
                  std::vector<std::string>* field,
                  std::initializer_list<const char*> options);

  template <class F>
  void Section(const char* name, F&& visit) {
    const std::optional<YAML::Node> node = Take(name);
    if (!node || node->IsNull()) return;
    if (!node->IsMap()) Fail(*node, name, "expected a map of keys, got " + Describe(*node));
    frames_.push_back({*node, Prefix() + name + ".", {}});
    visit();
    CloseFrame();
  }

  template <class Elem, class F>
  void List(const char* name, std::vector<Elem>* list, F&& visit) {
    const std::optional<YAML::Node> node = Take(name);
    if (!node) return;
    list->clear();
    if (node->IsNull()) return;
    if (!node->IsSequence()) Fail(*node, name, "expected a list, got " + Describe(*node));
    list->resize(node->size());
    for (std::size_t i = 0; i < node->size(); ++i) {
      const YAML::Node element = (*node)[i];
      const std::string index = std::string(name) + "." + std::to_string(i);
      if (!element.IsMap()) {
        Fail(element, index, "expected a map of keys, got " + Describe(element));
      }
      frames_.push_back({element, Prefix() + index + ".", {}});
      visit((*list)[i]);
      CloseFrame();
    }
  }

 private:
  struct Frame {
    YAML::Node map;
    std::string prefix;              // key path of this map, "world." ("" at the top)
    std::vector<std::string> known;  // keys the struct declared at this level
  };

  std::string Prefix() const { return frames_.back().prefix; }
  std::optional<YAML::Node> Take(const char* name);
  std::string ScalarText(const YAML::Node& node, const std::string& name);
  std::string Where(const YAML::Node& node) const;
  static std::string Describe(const YAML::Node& node);
  static std::string ExpectedOneOf(const std::vector<std::string>& names, const std::string& got);
  void CloseFrame();
  [[noreturn]] void Fail(const YAML::Node& node, const std::string& name, const std::string& what);

  std::string source_;
  KeyOrigins* origins_;
  std::vector<Frame> frames_;
};

// Applies one "--set key.path=value" to a config struct: VisitFields(config, setter);
// setter.Finish(all_keys). In a list, index == size appends an element with defaults; the list
// itself takes a YAML list of maps: --set gnss.outages=[] clears it.
class SetVisitor {
 public:
  SetVisitor(const std::string& assignment, KeyOrigins* origins);

  // Fails with "unknown key" (and a suggestion from `all_keys`) if no key matched.
  void Finish(const std::vector<std::string>& all_keys) const;

  template <class T, class L, class H>
  void Value(const char* name, T* field, L min, H max) {
    if (!Matches(name)) return;
    Check(ParseNumber(value_, static_cast<T>(min), static_cast<T>(max), field));
  }

  void Flag(const char* name, bool* field);
  void Text(const char* name, std::string* field);
  void Choice(const char* name, std::string* field, std::initializer_list<const char*> options);

  template <class E>
  void Choice(const char* name,
              E* field,
              std::initializer_list<std::pair<const char*, E>> options) {
    if (!Matches(name)) return;
    std::vector<std::string> names;
    for (const auto& [option, value] : options) {
      if (value_ == option) {
        *field = value;
        return;
      }
      names.emplace_back(option);
    }
    Check("expected one of " + JoinNames(names) + ", got '" + value_ + "'");
  }

  void ChoiceList(const char* name,
                  std::vector<std::string>* field,
                  std::initializer_list<const char*> options);

  template <class F>
  void Section(const char* name, F&& visit) {
    const std::string path = prefix_ + name;
    if (key_ == path) {
      Check("is a section: set one of its keys, e.g. --set " + path + ".<key>=VALUE");
    }
    if (key_.compare(0, path.size() + 1, path + ".") != 0) return;
    const std::string saved = prefix_;
    prefix_ = path + ".";
    visit();
    prefix_ = saved;
  }

  template <class Elem, class F>
  void List(const char* name, std::vector<Elem>* list, F&& visit) {
    const std::string path = prefix_ + name;
    if (key_ == path) {
      ReplaceList(path, list, visit);
      return;
    }
    if (key_.compare(0, path.size() + 1, path + ".") != 0) return;
    const std::size_t index = ListIndex(path, list->size());
    if (index == list->size()) list->emplace_back();
    const std::string saved = prefix_;
    prefix_ = path + "." + std::to_string(index) + ".";
    visit((*list)[index]);
    prefix_ = saved;
  }

 private:
  // One key of one element of a list value: element index, key path inside it, value.
  struct ListItem {
    std::size_t element = 0;
    std::string key;
    std::string value;
  };

  // --set path=[] clears the list; --set 'path=[{k: v, ...}, ...]' replaces it, each element
  // starting from defaults and taking its keys as --set path.N.k=v would.
  template <class Elem, class F>
  void ReplaceList(const std::string& path, std::vector<Elem>* list, F&& visit) {
    std::size_t elements = 0;
    const std::vector<ListItem> items = ParseListValue(path, &elements);
    list->clear();
    list->resize(elements);
    const std::string key = key_;
    const std::string value = value_;
    const std::string saved = prefix_;
    for (const ListItem& item : items) {
      key_ = path + "." + std::to_string(item.element) + "." + item.key;
      value_ = item.value;
      applied_ = false;
      prefix_ = path + "." + std::to_string(item.element) + ".";
      visit((*list)[item.element]);
      if (!applied_) {
        throw glio::InputError("--set " + assignment_ + ": element " +
                               std::to_string(item.element) + " has an unknown key '" + item.key +
                               "'");
      }
    }
    key_ = key;
    value_ = value;
    prefix_ = saved;
    applied_ = true;
    (*origins_)[key_] = "--set " + assignment_;
  }

  // Parses value_ as a YAML list of maps (flow style); throws glio::InputError naming the key.
  std::vector<ListItem> ParseListValue(const std::string& path, std::size_t* elements) const;
  bool Matches(const char* name);
  std::size_t ListIndex(const std::string& path, std::size_t size) const;
  void Check(const std::string& error) const;  // throws unless error is empty

  std::string assignment_;
  std::string key_;
  std::string value_;
  std::string prefix_;
  bool applied_ = false;
  KeyOrigins* origins_;
};

// Writes a config struct as a YAML block map: VisitFields(config, printer) between
// out << YAML::BeginMap and out << YAML::EndMap.
class YamlPrintVisitor {
 public:
  explicit YamlPrintVisitor(YAML::Emitter* out) : out_(out) {}

  template <class T, class L, class H>
  void Value(const char* name, T* field, L, H) {
    *out_ << YAML::Key << name << YAML::Value << FormatNumber(*field);
  }

  void Flag(const char* name, bool* field);
  void Text(const char* name, std::string* field);
  void Choice(const char* name, std::string* field, std::initializer_list<const char*> options);

  template <class E>
  void Choice(const char* name,
              E* field,
              std::initializer_list<std::pair<const char*, E>> options) {
    for (const auto& [option, value] : options) {
      if (*field == value) {
        *out_ << YAML::Key << name << YAML::Value << option;
        return;
      }
    }
    *out_ << YAML::Key << name << YAML::Value << YAML::Null;
  }

  void ChoiceList(const char* name,
                  std::vector<std::string>* field,
                  std::initializer_list<const char*> options);

  template <class F>
  void Section(const char* name, F&& visit) {
    *out_ << YAML::Key << name << YAML::Value << YAML::BeginMap;
    visit();
    *out_ << YAML::EndMap;
  }

  template <class Elem, class F>
  void List(const char* name, std::vector<Elem>* list, F&& visit) {
    *out_ << YAML::Key << name << YAML::Value;
    if (list->empty()) {
      *out_ << YAML::Flow << YAML::BeginSeq << YAML::EndSeq;
      return;
    }
    *out_ << YAML::BeginSeq;
    for (Elem& element : *list) {
      *out_ << YAML::BeginMap;
      visit(element);
      *out_ << YAML::EndMap;
    }
    *out_ << YAML::EndSeq;
  }

 private:
  YAML::Emitter* out_;
};

// Lists every key path ("world.rows", "gnss.outages.N.start_s": N stands for a list index).
class KeyListVisitor {
 public:
  const std::vector<std::string>& keys() const { return keys_; }

  template <class T, class L, class H>
  void Value(const char* name, T*, L, H) {
    Add(name);
  }
  void Flag(const char* name, bool*) { Add(name); }
  void Text(const char* name, std::string*) { Add(name); }
  void Choice(const char* name, std::string*, std::initializer_list<const char*>) { Add(name); }
  template <class E>
  void Choice(const char* name, E*, std::initializer_list<std::pair<const char*, E>>) {
    Add(name);
  }
  void ChoiceList(const char* name, std::vector<std::string>*, std::initializer_list<const char*>) {
    Add(name);
  }

  template <class F>
  void Section(const char* name, F&& visit) {
    const std::string saved = prefix_;
    prefix_ += std::string(name) + ".";
    visit();
    prefix_ = saved;
  }

  template <class Elem, class F>
  void List(const char* name, std::vector<Elem>*, F&& visit) {
    const std::string saved = prefix_;
    prefix_ += std::string(name) + ".N.";
    Elem element{};
    visit(element);
    prefix_ = saved;
  }

 private:
  void Add(const char* name) { keys_.push_back(prefix_ + name); }

  std::string prefix_;
  std::vector<std::string> keys_;
};

}  // namespace harness
