#pragma once
// Typed, located access to a YAML document: every value read names its key
// path, every problem is collected with its line and column, and all of a
// file's problems are reported together as one ConfigError.
#include <yaml-cpp/yaml.h>

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace ascentopt::problems {

struct ConfigIssue {
  std::string key_path;
  int line = 0;    // 1-based; 0 when unknown
  int column = 0;  // 1-based
  std::string message;
};

class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, std::vector<ConfigIssue> issues);
  const std::vector<ConfigIssue>& issues() const { return issues_; }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::vector<ConfigIssue> issues_;
};

// Allowed range of a number, with the unit for the message.
struct Range {
  std::optional<double> min, max;
  bool min_exclusive = false, max_exclusive = false;
  std::string unit;

  static Range positive(std::string unit = {}) { return {0.0, std::nullopt, true, false, std::move(unit)}; }
  static Range non_negative(std::string unit = {}) { return {0.0, std::nullopt, false, false, std::move(unit)}; }
  static Range closed(double lo, double hi, std::string unit = {}) { return {lo, hi, false, false, std::move(unit)}; }
  static Range any(std::string unit = {}) { return {std::nullopt, std::nullopt, false, false, std::move(unit)}; }
  bool contains(double x) const;
  std::string describe() const;
};

// A map node with its key path, read through one ConfigReader.
class ConfigReader;
class ConfigMap {
 public:
  ConfigMap(ConfigReader& reader, YAML::Node node, std::string path);

  bool has(const std::string& key) const;
  std::string child_path(const std::string& key) const;
  YAML::Node node() const { return node_; }
  const std::string& path() const { return path_; }

  // Reads a number; a missing key uses the default, or is an error without one.
  double number(const std::string& key, const Range& range, std::optional<double> fallback = std::nullopt);
  std::optional<double> optional_number(const std::string& key, const Range& range);
  int integer(const std::string& key, int min, int max, std::optional<int> fallback = std::nullopt);
  bool boolean(const std::string& key, std::optional<bool> fallback = std::nullopt);
  std::string string(const std::string& key, std::optional<std::string> fallback = std::nullopt);
  std::string choice(const std::string& key, const std::vector<std::string>& allowed,
                     std::optional<std::string> fallback = std::nullopt);
  std::vector<std::string> string_list(const std::string& key, bool required);
  std::optional<ConfigMap> map(const std::string& key, bool required);
  // Elements of a sequence of maps; a missing or empty required sequence is an error.
  std::vector<ConfigMap> list_of_maps(const std::string& key, bool required);
  // Every key not in `allowed` is an error ("unknown key").
  void only_keys(const std::vector<std::string>& allowed);
  // An error attached to one key of this map (or to the map itself when key is empty).
  void error(const std::string& key, const std::string& message);

 private:
  ConfigReader& reader_;
  YAML::Node node_;
  std::string path_;
};

class ConfigReader {
 public:
  // Parses the file; syntax errors are reported as ConfigError at once.
  explicit ConfigReader(const std::string& file);
  ConfigMap root();
  void add(const std::string& key_path, const YAML::Node& where, const std::string& message);
  void add(const std::string& key_path, int line, int column, const std::string& message);
  bool has_errors() const { return !issues_.empty(); }
  void throw_if_errors() const;
  std::vector<std::string> warnings;

 private:
  std::string file_;
  YAML::Node document_;
  std::vector<ConfigIssue> issues_;
};

}  // namespace ascentopt::problems
