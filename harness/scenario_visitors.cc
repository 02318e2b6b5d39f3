// Non-template parts of the scenario visitors.
#include "harness/scenario_visitors.h"

#include <algorithm>

namespace harness {
namespace {

std::vector<std::string> Names(std::initializer_list<const char*> options) {
  return std::vector<std::string>(options.begin(), options.end());
}

bool Contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

// "glio,lio" or "[glio, lio]" -> {"glio", "lio"}.
std::vector<std::string> SplitList(std::string text) {
  if (!text.empty() && text.front() == '[' && text.back() == ']') {
    text = text.substr(1, text.size() - 2);
  }
  std::vector<std::string> items;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    std::size_t end = text.find(',', begin);
    if (end == std::string::npos) end = text.size();
    std::string item = text.substr(begin, end - begin);
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (!item.empty()) items.push_back(item);
    begin = end + 1;
  }
  return items;
}

}  // namespace

// ---- YamlReadVisitor ---------------------------------------------------------------------

YamlReadVisitor::YamlReadVisitor(const YAML::Node& root, std::string source, KeyOrigins* origins)
    : source_(std::move(source)), origins_(origins) {
  frames_.push_back({root, "", {}});
}

void YamlReadVisitor::Finish() { CloseFrame(); }

std::optional<YAML::Node> YamlReadVisitor::Take(const char* name) {
  Frame& frame = frames_.back();
  frame.known.emplace_back(name);
  if (!frame.map.IsMap()) return std::nullopt;
  for (auto it = frame.map.begin(); it != frame.map.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == name) {
      (*origins_)[frame.prefix + name] = Where(it->first);
      return it->second;
    }
  }
  return std::nullopt;
}

std::string YamlReadVisitor::ScalarText(const YAML::Node& node, const std::string& name) {
  if (node.IsScalar()) return node.Scalar();
  if (node.IsNull()) return "";
  Fail(node, name, "expected a single value, got " + Describe(node));
}

std::string YamlReadVisitor::Where(const YAML::Node& node) const {
  const YAML::Mark mark = node.Mark();
  if (mark.is_null() || mark.line < 0) return source_;
  return source_ + ":" + std::to_string(mark.line + 1);
}

std::string YamlReadVisitor::Describe(const YAML::Node& node) {
  if (node.IsMap()) return "a map";
  if (node.IsSequence()) return "a list";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  return "nothing";
}

std::string YamlReadVisitor::ExpectedOneOf(const std::vector<std::string>& names,
                                           const std::string& got) {
  return "expected one of " + JoinNames(names) + ", got '" + got + "'";
}

void YamlReadVisitor::CloseFrame() {
  const Frame& frame = frames_.back();
  if (frame.map.IsMap()) {
    std::map<std::string, int> first_line;
    for (auto it = frame.map.begin(); it != frame.map.end(); ++it) {
      if (!it->first.IsScalar()) {
        throw glio::InputError(Where(it->first) + ": keys must be plain names, got " +
                               Describe(it->first));
      }
      const std::string key = it->first.Scalar();
      const std::string path = frame.prefix + key;
      const int line = it->first.Mark().line + 1;
      if (!first_line.emplace(key, line).second) {
        throw glio::InputError(Where(it->first) + ": duplicate key '" + path + "' (first at line " +
                               std::to_string(first_line[key]) + ")");
      }
      if (std::find(frame.known.begin(), frame.known.end(), key) == frame.known.end()) {
        std::vector<std::string> candidates;
        for (const std::string& known : frame.known) candidates.push_back(frame.prefix + known);
        const std::string suggestion = SuggestKey(path, candidates);
        std::string message = Where(it->first) + ": unknown key '" + path + "'";
        if (!suggestion.empty()) message += " (did you mean '" + suggestion + "'?)";
        throw glio::InputError(message);
      }
    }
  }
  frames_.pop_back();
}

void YamlReadVisitor::Fail(const YAML::Node& node,
                           const std::string& name,
                           const std::string& what) {
  const std::string path = Prefix() + name;
  const bool is_range = what.compare(0, 5, "must ") == 0;
  throw glio::InputError(Where(node) + ": " + path + (is_range ? " " : ": ") + what);
}

void YamlReadVisitor::Flag(const char* name, bool* field) {
  const std::optional<YAML::Node> node = Take(name);
  if (!node) return;
  const std::string error = ParseBool(ScalarText(*node, name), field);
  if (!error.empty()) Fail(*node, name, error);
}

void YamlReadVisitor::Text(const char* name, std::string* field) {
  const std::optional<YAML::Node> node = Take(name);
  if (!node) return;
  const std::string text = ScalarText(*node, name);
  if (text.empty()) Fail(*node, name, "expected a text, got nothing");
  *field = text;
}

void YamlReadVisitor::Choice(const char* name,
                             std::string* field,
                             std::initializer_list<const char*> options) {
  const std::optional<YAML::Node> node = Take(name);
  if (!node) return;
  const std::string text = ScalarText(*node, name);
  const std::vector<std::string> names = Names(options);
  if (!Contains(names, text)) Fail(*node, name, ExpectedOneOf(names, text));
  *field = text;
}

void YamlReadVisitor::ChoiceList(const char* name,
                                 std::vector<std::string>* field,
                                 std::initializer_list<const char*> options) {
  const std::optional<YAML::Node> node = Take(name);
  if (!node) return;
  const std::vector<std::string> names = Names(options);
  std::vector<std::string> items;
  if (node->IsScalar()) {
    items.push_back(node->Scalar());
  } else if (node->IsSequence()) {
    for (std::size_t i = 0; i < node->size(); ++i) {
      items.push_back(ScalarText((*node)[i], std::string(name) + "." + std::to_string(i)));
    }
  } else {
    Fail(*node, name, "expected a list of " + JoinNames(names) + ", got " + Describe(*node));
  }
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (!Contains(names, items[i])) {
      const YAML::Node item = node->IsSequence() ? (*node)[i] : *node;
      Fail(item, std::string(name) + "." + std::to_string(i), ExpectedOneOf(names, items[i]));
    }
  }
  *field = items;
}

// ---- SetVisitor --------------------------------------------------------------------------

SetVisitor::SetVisitor(const std::string& assignment, KeyOrigins* origins)
    : assignment_(assignment), origins_(origins) {
  const std::size_t equals = assignment.find('=');
  if (equals == std::string::npos || equals == 0) {
    throw glio::InputError("--set " + assignment + ": expected KEY=VALUE, e.g. --set world.rows=4");
  }
  key_ = assignment.substr(0, equals);
  value_ = assignment.substr(equals + 1);
  key_.erase(key_.find_last_not_of(" \t") + 1);
  value_.erase(0, value_.find_first_not_of(" \t"));
  // Quotes the shell kept (--set "name='my run'").
  if (value_.size() >= 2 && (value_.front() == '\'' || value_.front() == '"') &&
      value_.back() == value_.front()) {
    value_ = value_.substr(1, value_.size() - 2);
  }
}

bool SetVisitor::Matches(const char* name) {
  if (key_ != prefix_ + name) return false;
  applied_ = true;
  (*origins_)[key_] = "--set " + assignment_;
  return true;
}

void SetVisitor::Check(const std::string& error) const {
  if (error.empty()) return;
  const bool is_range = error.compare(0, 5, "must ") == 0 || error.compare(0, 3, "is ") == 0;
  throw glio::InputError("--set " + key_ + (is_range ? " " : ": ") + error);
}

std::vector<SetVisitor::ListItem> SetVisitor::ParseListValue(const std::string& path,
                                                             std::size_t* elements) const {
  const std::string usage =
      ": expected a list of maps, e.g. --set " + path + "=[] (clear) or --set '" + path +
      "=[{key: value}]' (replace), or one element's key (--set " + path + ".0.<key>=VALUE)";
  YAML::Node node;
  try {
    node = YAML::Load(value_);
  } catch (const YAML::Exception& e) {
    throw glio::InputError("--set " + key_ + usage + "; got '" + value_ + "' (" + e.msg + ")");
  }
  if (!node.IsSequence())
    throw glio::InputError("--set " + key_ + usage + "; got '" + value_ + "'");
  std::vector<ListItem> items;
  *elements = node.size();
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node element = node[i];
    if (!element.IsMap()) {
      throw glio::InputError("--set " + key_ + ": element " + std::to_string(i) +
                             " must be a map of keys ({key: value, ...})");
    }
    for (const auto& kv : element) {
      if (!kv.first.IsScalar() || !kv.second.IsScalar()) {
        throw glio::InputError("--set " + key_ + ": element " + std::to_string(i) +
                               ": expected key: value with a plain value");
      }
      items.push_back({i, kv.first.Scalar(), kv.second.Scalar()});
    }
  }
  return items;
}

std::size_t SetVisitor::ListIndex(const std::string& path, std::size_t size) const {
  const std::string rest = key_.substr(path.size() + 1);
  const std::size_t dot = rest.find('.');
  const std::string index_text = rest.substr(0, dot);
  std::uint64_t index = 0;
  if (!ParseUint64(index_text, &index).empty()) {
    throw glio::InputError("--set " + key_ + ": expected a list index (0, 1, ...) after '" + path +
                           ".', got '" + index_text + "'");
  }
  if (index > size) {
    throw glio::InputError("--set " + key_ + ": list index " + index_text +
                           " is out of range: " + path + " has " + std::to_string(size) +
                           " element(s) (indices 0.." + std::to_string(size) + ", where " +
                           std::to_string(size) + " appends a new element)");
  }
  if (dot == std::string::npos) {
    throw glio::InputError("--set " + key_ + ": name a key of the element, e.g. --set " + key_ +
                           ".<key>=VALUE");
  }
  return static_cast<std::size_t>(index);
}

void SetVisitor::Finish(const std::vector<std::string>& all_keys) const {
  if (applied_) return;
  // Compare with list indices as "N", then put the user's indices back into the suggestion.
  std::vector<std::string> segments;
  std::vector<std::string> indices;
  std::string normalized;
  std::size_t begin = 0;
  while (begin <= key_.size()) {
    std::size_t end = key_.find('.', begin);
    if (end == std::string::npos) end = key_.size();
    std::string segment = key_.substr(begin, end - begin);
    std::uint64_t unused = 0;
    if (!segment.empty() && ParseUint64(segment, &unused).empty()) {
      indices.push_back(segment);
      segment = "N";
    }
    normalized += (normalized.empty() ? "" : ".") + segment;
    begin = end + 1;
  }
  std::string suggestion = SuggestKey(normalized, all_keys);
  for (const std::string& index : indices) {
    const std::size_t n = suggestion.find(".N.");
    if (n == std::string::npos) break;
    suggestion.replace(n + 1, 1, index);
  }
  std::string message = "--set " + assignment_ + ": unknown key '" + key_ + "'";
  if (!suggestion.empty()) message += " (did you mean '" + suggestion + "'?)";
  throw glio::InputError(message);
}

void SetVisitor::Flag(const char* name, bool* field) {
  if (Matches(name)) Check(ParseBool(value_, field));
}

void SetVisitor::Text(const char* name, std::string* field) {
  if (!Matches(name)) return;
  if (value_.empty()) Check("expected a text, got nothing");
  *field = value_;
}

void SetVisitor::Choice(const char* name,
                        std::string* field,
                        std::initializer_list<const char*> options) {
  if (!Matches(name)) return;
  const std::vector<std::string> names = Names(options);
  if (!Contains(names, value_)) {
    Check("expected one of " + JoinNames(names) + ", got '" + value_ + "'");
  }
  *field = value_;
}

void SetVisitor::ChoiceList(const char* name,
                            std::vector<std::string>* field,
                            std::initializer_list<const char*> options) {
  if (!Matches(name)) return;
  const std::vector<std::string> names = Names(options);
  const std::vector<std::string> items = SplitList(value_);
  if (items.empty()) Check("expected a list of " + JoinNames(names) + ", got nothing");
  for (const std::string& item : items) {
    if (!Contains(names, item)) {
      Check("expected a list of " + JoinNames(names) + ", got '" + item + "'");
    }
  }
  *field = items;
}

// ---- YamlPrintVisitor --------------------------------------------------------------------

void YamlPrintVisitor::Flag(const char* name, bool* field) {
  *out_ << YAML::Key << name << YAML::Value << (*field ? "true" : "false");
}

void YamlPrintVisitor::Text(const char* name, std::string* field) {
  *out_ << YAML::Key << name << YAML::Value << *field;
}

void YamlPrintVisitor::Choice(const char* name,
                              std::string* field,
                              std::initializer_list<const char*>) {
  *out_ << YAML::Key << name << YAML::Value << *field;
}

void YamlPrintVisitor::ChoiceList(const char* name,
                                  std::vector<std::string>* field,
                                  std::initializer_list<const char*>) {
  *out_ << YAML::Key << name << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const std::string& item : *field) *out_ << item;
  *out_ << YAML::EndSeq;
}

}  // namespace harness
