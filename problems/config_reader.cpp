#include "problems/config_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace ascentopt::problems {

namespace {
std::string format_issues(const std::string& file, const std::vector<ConfigIssue>& issues) {
  std::ostringstream os;
  os << issues.size() << (issues.size() == 1 ? " error" : " errors") << " in " << file << ":";
  for (const auto& i : issues) {
    os << "\n  " << file;
    if (i.line > 0) os << ":" << i.line << ":" << i.column;
    os << ": " << (i.key_path.empty() ? "(document)" : i.key_path) << ": " << i.message;
  }
  return os.str();
}

std::string node_text(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  return "nothing";
}

std::string format_number(double x) { return fmt::format("{:g}", x); }
}  // namespace

ConfigError::ConfigError(std::string file, std::vector<ConfigIssue> issues)
    : std::runtime_error(format_issues(file, issues)), file_(std::move(file)), issues_(std::move(issues)) {}

bool Range::contains(double x) const {
  if (min && (min_exclusive ? !(x > *min) : !(x >= *min))) return false;
  if (max && (max_exclusive ? !(x < *max) : !(x <= *max))) return false;
  return true;
}

std::string Range::describe() const {
  const std::string u = unit.empty() ? "" : " " + unit;
  if (min && max) return fmt::format("between {} and {}{}", format_number(*min), format_number(*max), u);
  if (min) return fmt::format("{} {}{}", min_exclusive ? ">" : ">=", format_number(*min), u);
  if (max) return fmt::format("{} {}{}", max_exclusive ? "<" : "<=", format_number(*max), u);
  return "a finite number" + u;
}

ConfigReader::ConfigReader(const std::string& file) : file_(file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(file, {{"", 0, 0, "cannot open the file"}});
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  if (text.find('\0') != std::string::npos)
    throw ConfigError(file, {{"", 0, 0, "the file is binary, not YAML text"}});
  try {
    document_ = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(file, {{"", e.mark.line + 1, e.mark.column + 1, "YAML syntax error: " + e.msg}});
  }
  if (!document_.IsMap()) {
    throw ConfigError(file, {{"", 1, 1, document_.IsNull() ? "the file is empty: expected a mission map"
                                                           : "expected a map of mission sections at the top level"}});
  }
}

ConfigMap ConfigReader::root() { return ConfigMap(*this, document_, ""); }

void ConfigReader::add(const std::string& key_path, const YAML::Node& where, const std::string& message) {
  const YAML::Mark mark = where.Mark();
  add(key_path, mark.line >= 0 ? mark.line + 1 : 0, mark.column >= 0 ? mark.column + 1 : 0, message);
}

void ConfigReader::add(const std::string& key_path, int line, int column, const std::string& message) {
  issues_.push_back({key_path, line, column, message});
}

void ConfigReader::throw_if_errors() const {
  if (!issues_.empty()) throw ConfigError(file_, issues_);
}

ConfigMap::ConfigMap(ConfigReader& reader, YAML::Node node, std::string path)
    : reader_(reader), node_(std::move(node)), path_(std::move(path)) {}

bool ConfigMap::has(const std::string& key) const { return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull(); }

std::string ConfigMap::child_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

void ConfigMap::error(const std::string& key, const std::string& message) {
  if (!key.empty() && node_.IsMap() && node_[key].IsDefined()) {
    reader_.add(child_path(key), node_[key], message);
  } else {
    reader_.add(key.empty() ? path_ : child_path(key), node_, message);
  }
}

double ConfigMap::number(const std::string& key, const Range& range, std::optional<double> fallback) {
  if (!has(key)) {
    if (fallback) return *fallback;
    error(key, "missing required key (" + range.describe() + ")");
    return range.min.value_or(0.0) + (range.min_exclusive ? 1.0 : 0.0);
  }
  auto value = optional_number(key, range);
  return value ? *value : (fallback ? *fallback : range.min.value_or(0.0) + (range.min_exclusive ? 1.0 : 0.0));
}

std::optional<double> ConfigMap::optional_number(const std::string& key, const Range& range) {
  if (!has(key)) return std::nullopt;
  const YAML::Node n = node_[key];
  double x = 0.0;
  bool ok = n.IsScalar();
  if (ok) {
    try {
      x = n.as<double>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  if (!ok) {
    error(key, "expected a number (" + range.describe() + "), got " + node_text(n));
    return std::nullopt;
  }
  if (!std::isfinite(x)) {
    error(key, "expected a finite number, got " + node_text(n));
    return std::nullopt;
  }
  if (!range.contains(x)) {
    error(key, "value " + format_number(x) + " is out of range: must be " + range.describe());
    return std::nullopt;
  }
  return x;
}

int ConfigMap::integer(const std::string& key, int min, int max, std::optional<int> fallback) {
  if (!has(key)) {
    if (fallback) return *fallback;
    error(key, fmt::format("missing required key (an integer between {} and {})", min, max));
    return min;
  }
  const YAML::Node n = node_[key];
  long long v = 0;
  bool ok = n.IsScalar();
  if (ok) {
    try {
      v = n.as<long long>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  if (!ok || v < min || v > max) {
    error(key, fmt::format("expected an integer between {} and {}, got {}", min, max, node_text(n)));
    return fallback.value_or(min);
  }
  return static_cast<int>(v);
}

bool ConfigMap::boolean(const std::string& key, std::optional<bool> fallback) {
  if (!has(key)) {
    if (fallback) return *fallback;
    error(key, "missing required key (true or false)");
    return false;
  }
  const YAML::Node n = node_[key];
  try {
    if (n.IsScalar()) return n.as<bool>();
  } catch (const YAML::Exception&) {
  }
  error(key, "expected true or false, got " + node_text(n));
  return fallback.value_or(false);
}

std::string ConfigMap::string(const std::string& key, std::optional<std::string> fallback) {
  if (!has(key)) {
    if (fallback) return *fallback;
    error(key, "missing required key (a string)");
    return {};
  }
  const YAML::Node n = node_[key];
  if (!n.IsScalar()) {
    error(key, "expected a string, got " + node_text(n));
    return fallback.value_or("");
  }
  return n.Scalar();
}

std::string ConfigMap::choice(const std::string& key, const std::vector<std::string>& allowed,
                              std::optional<std::string> fallback) {
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  if (!has(key)) {
    if (fallback) return *fallback;
    error(key, "missing required key (one of: " + list + ")");
    return allowed.front();
  }
  const YAML::Node n = node_[key];
  if (n.IsScalar() && std::find(allowed.begin(), allowed.end(), n.Scalar()) != allowed.end()) return n.Scalar();
  error(key, "expected one of: " + list + "; got " + node_text(n));
  return fallback.value_or(allowed.front());
}

std::vector<std::string> ConfigMap::string_list(const std::string& key, bool required) {
  std::vector<std::string> out;
  if (!has(key)) {
    if (required) error(key, "missing required key (a list of names)");
    return out;
  }
  const YAML::Node n = node_[key];
  if (n.IsScalar()) return {n.Scalar()};
  if (!n.IsSequence()) {
    error(key, "expected a list of names, got " + node_text(n));
    return out;
  }
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsScalar()) {
      reader_.add(child_path(key) + "[" + std::to_string(i) + "]", n[i], "expected a name, got " + node_text(n[i]));
      continue;
    }
    out.push_back(n[i].Scalar());
  }
  return out;
}

std::optional<ConfigMap> ConfigMap::map(const std::string& key, bool required) {
  if (!has(key)) {
    if (required) error(key, "missing required section");
    return std::nullopt;
  }
  const YAML::Node n = node_[key];
  if (!n.IsMap()) {
    error(key, "expected a map, got " + node_text(n));
    return std::nullopt;
  }
  return ConfigMap(reader_, n, child_path(key));
}

std::vector<ConfigMap> ConfigMap::list_of_maps(const std::string& key, bool required) {
  std::vector<ConfigMap> out;
  if (!has(key)) {
    if (required) error(key, "missing required list");
    return out;
  }
  const YAML::Node n = node_[key];
  if (!n.IsSequence() || n.size() == 0) {
    error(key, "expected a non-empty list, got " + node_text(n));
    return out;
  }
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string p = child_path(key) + "[" + std::to_string(i) + "]";
    if (!n[i].IsMap()) {
      reader_.add(p, n[i], "expected a map, got " + node_text(n[i]));
      continue;
    }
    out.emplace_back(reader_, n[i], p);
  }
  return out;
}

void ConfigMap::only_keys(const std::vector<std::string>& allowed) {
  if (!node_.IsMap()) return;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string key = it->first.IsScalar() ? it->first.Scalar() : "?";
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      reader_.add(child_path(key), it->first, "unknown key (allowed here: " + list + ")");
    }
  }
}

}  // namespace ascentopt::problems
