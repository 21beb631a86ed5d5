#pragma once
// Typed, located access to a YAML document: every value read names its key
// path, every problem is collected with its line and column, and all of a
// file's problems are reported together as one ConfigError.
//
// The text is screened before yaml-cpp sees it (size, encoding, control
// characters, tabs in the indentation), then walked once as a stream of
// parser events to find what yaml-cpp 0.7 accepts silently or handles badly:
// duplicate keys (it keeps both and lookups see only one), extra documents
// (YAML::Load drops them) and deep nesting (its parser recurses per level).
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace ascentopt::problems {

struct ConfigIssue {
  std::string key_path;
  int line = 0;    // 1-based; 0 when unknown
  int column = 0;  // 1-based, in bytes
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

// A valid mission file that an optimiser cannot take (its phase plan, its
// stage drops): a problem of the input, so exit 2 like a ConfigError, naming
// the key that makes it so. An std::invalid_argument, so that callers who
// only ask "can this be optimised?" (the bench suite) need not know it.
class UnsupportedMission : public std::invalid_argument {
 public:
  UnsupportedMission(std::string key_path, const std::string& message)
      : std::invalid_argument(key_path + ": " + message), key_path_(std::move(key_path)) {}
  const std::string& key_path() const { return key_path_; }

 private:
  std::string key_path_;
};

// Limits on what a hand-written mission file may be; anything beyond them is
// rejected with a message before it can cost memory or stack.
inline constexpr std::size_t kMaxConfigBytes = std::size_t{1} << 20;  // 1 MiB
inline constexpr int kMaxConfigNesting = 64;    // maps and lists inside each other
inline constexpr std::size_t kMaxConfigIssues = 100;  // reported; the rest are counted
inline constexpr std::size_t kMaxTextLength = 200;    // a name or other text value, bytes

// Generous sanity bounds of every mission file's physical values: they
// catch unit slips and keep sums and products of the inputs finite; the
// physical checks are the lower ends of each key's range and the
// cross-field checks.
namespace sanity {
inline constexpr double kMaxMass = 1e10;            // kg, per stage unit or payload
inline constexpr double kMaxForce = 1e11;           // N
inline constexpr double kMaxMassFlow = 1e8;         // kg/s
inline constexpr double kMaxIsp = 1e6;              // s
inline constexpr double kMaxExhaustSpeed = 1e7;     // m/s
inline constexpr double kMaxAltitude = 1e9;         // m
inline constexpr double kMaxLength = 1e10;          // m
inline constexpr double kMaxSpeed = 1e5;            // m/s
inline constexpr double kMaxDuration = 1e8;         // s
inline constexpr double kMaxArea = 1e6;             // m^2
inline constexpr double kMaxTemperature = 1e5;      // K
inline constexpr double kMaxSpecificEnergy = 1e12;  // J/kg
inline constexpr double kMaxRate = 360.0;           // deg/s
}  // namespace sanity

// A value quoted for a message: control characters and bytes that are not
// UTF-8 escaped, long values cut, so a message is always one clean line.
std::string quoted_value(std::string_view text, std::size_t max_bytes = 60);

// The name in `names` closest to `word` by edit distance, when it is close
// enough to be a slip (at most 2 edits, or a prefix); empty otherwise.
std::string did_you_mean(const std::string& word, const std::vector<std::string>& names);
// " (did you mean 'x'?)" for messages, or nothing.
std::string did_you_mean_suffix(const std::string& word, const std::vector<std::string>& names);

// Allowed range of a number, with the unit for the message.
struct Range {
  std::optional<double> min, max;
  bool min_exclusive = false, max_exclusive = false;
  std::string unit;

  static Range positive(std::string unit = {}) { return {0.0, std::nullopt, true, false, std::move(unit)}; }
  static Range non_negative(std::string unit = {}) { return {0.0, std::nullopt, false, false, std::move(unit)}; }
  // (0, hi]: a physical quantity with a generous upper sanity bound.
  static Range positive_up_to(double hi, std::string unit = {}) { return {0.0, hi, true, false, std::move(unit)}; }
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
  // False once an error was recorded for the key (or anything below it):
  // cross-field checks skip values that are already wrong, so one mistake
  // gives one message instead of a cascade.
  bool valid(const std::string& key) const;

  // Reads a number; a missing key uses the default, or is an error without one.
  double number(const std::string& key, const Range& range, std::optional<double> fallback = std::nullopt);
  std::optional<double> optional_number(const std::string& key, const Range& range);
  int integer(const std::string& key, int min, int max, std::optional<int> fallback = std::nullopt);
  bool boolean(const std::string& key, std::optional<bool> fallback = std::nullopt);
  // One line of text: no control characters, valid UTF-8, at most kMaxTextLength bytes.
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
  // A warning with the key path and line, for things the thesis only warns about.
  void warning(const std::string& key, const std::string& message);

 private:
  // Read-only lookup: a non-const YAML::Node::operator[] would insert the key.
  YAML::Node child(const std::string& key) const;
  bool text_ok(const std::string& path, const YAML::Node& n, const std::string& what);

  ConfigReader& reader_;
  YAML::Node node_;
  std::string path_;
};

class ConfigReader {
 public:
  // Reads and parses the file; problems that leave no document to read
  // (unreadable, not text, syntax errors, too deep) throw ConfigError at once,
  // others (duplicate keys, extra documents) are collected with the rest.
  explicit ConfigReader(const std::string& file);
  struct FromText {};
  // The same for text already in memory; `name` stands for the file in messages.
  ConfigReader(FromText, const std::string& text, const std::string& name);
  struct FromDocument {};
  // A document parsed (and checked) from other text, whose plain scalars
  // were then set to the values that `text` carries (MissionTemplate): read
  // as `text` would be, without its parse. `text` is what text() returns;
  // the nodes' marks stay those of the text parsed, so a reader that finds
  // values by their offsets in text() (a tune: section) needs FromText.
  ConfigReader(FromDocument, YAML::Node document, std::string text, std::string name);

  ConfigMap root();
  void add(const std::string& key_path, const YAML::Node& where, const std::string& message);
  void add(const std::string& key_path, int line, int column, const std::string& message);
  void warn(const std::string& key_path, const YAML::Node& where, const std::string& message);
  bool has_errors() const { return !issues_.empty() || dropped_ > 0; }
  bool has_issue_at(const std::string& key_path) const;
  void throw_if_errors() const;
  const std::string& file() const { return file_; }
  // The text as read, for a command that writes an edited copy (tune).
  const std::string& text() const { return text_; }
  std::vector<std::string> warnings;

 private:
  void parse(const std::string& text);
  [[noreturn]] void fail_now() const;

  std::string file_;
  std::string text_;
  YAML::Node document_;
  std::vector<ConfigIssue> issues_;
  std::size_t dropped_ = 0;               // issues beyond kMaxConfigIssues
  std::set<std::string> paths_with_issues_;
};

// What yaml-cpp throws while values are read, as a ConfigError at its mark.
inline ConfigError yaml_read_error(const std::string& name, const YAML::Exception& e) {
  return ConfigError(name, {{"", e.mark.line + 1, e.mark.column + 1, "cannot read the YAML: " + quoted_value(e.msg, 200)}});
}

// The one YAML guard of every loader: reads an already parsed file so that
// callers (and the fuzzer) see ConfigError and nothing else from any input.
// A command parses its file once (ConfigReader) and hands it to each loader
// it needs (the mission, its optimize: and tune: sections, the kind).
template <typename Read>
auto read_guarded(ConfigReader& reader, Read read) {
  try {
    return read(reader);
  } catch (const ConfigError&) {
    throw;
  } catch (const YAML::Exception& e) {
    throw yaml_read_error(reader.file(), e);
  }
}

// The same for a file by its path (parsed here) or text in memory.
template <typename Read>
auto read_file_guarded(const std::string& path, Read read) {
  ConfigReader reader(path);
  return read_guarded(reader, read);
}
template <typename Read>
auto read_text_guarded(const std::string& text, const std::string& name, Read read) {
  ConfigReader reader(ConfigReader::FromText{}, text, name);
  return read_guarded(reader, read);
}

// The root `kind:` of a parsed file: "launch" (a thesis mission) when it has
// none; "launch3d", a benchmark's kind or "power_limited" otherwise.
std::string file_kind(ConfigReader& reader);

}  // namespace ascentopt::problems
