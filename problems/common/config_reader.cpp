#include "problems/common/config_reader.hpp"

#include <fmt/format.h>
#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <system_error>

namespace ascentopt::problems {

namespace {

// Length of the UTF-8 sequence starting at s[i], or 0 when it is not valid
// UTF-8 (overlong forms, surrogates and code points above U+10FFFF included).
std::size_t utf8_length(std::string_view s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = b(i);
  if (c < 0x80) return 1;
  std::size_t n = 0;
  unsigned cp = 0, min = 0;
  if ((c & 0xE0) == 0xC0) n = 2, cp = c & 0x1F, min = 0x80;
  else if ((c & 0xF0) == 0xE0) n = 3, cp = c & 0x0F, min = 0x800;
  else if ((c & 0xF8) == 0xF0) n = 4, cp = c & 0x07, min = 0x10000;
  else return 0;
  if (i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((b(i + k) & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (b(i + k) & 0x3F);
  }
  if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;
  return n;
}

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
  if (n.IsScalar()) return quoted_value(n.Scalar());
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  return "nothing";
}

std::string format_number(double x) { return fmt::format("{:g}", x); }

enum class Parsed { ok, not_a_number, not_finite, overflow };

// A YAML 1.2 core-schema float (or integer), parsed here rather than by
// yaml-cpp's stream conversion so that an overflow ("1e999") and a NaN or
// infinity are told apart from text that is not a number at all.
Parsed parse_number(std::string_view s, double& out) {
  static constexpr std::string_view kInf[] = {".inf", ".Inf", ".INF", "+.inf", "+.Inf", "+.INF", "-.inf", "-.Inf", "-.INF"};
  static constexpr std::string_view kNaN[] = {".nan", ".NaN", ".NAN"};
  for (auto v : kInf) if (s == v) return Parsed::not_finite;
  for (auto v : kNaN) if (s == v) return Parsed::not_finite;
  if (!s.empty() && s.front() == '+') {
    s.remove_prefix(1);  // from_chars takes no '+'
    if (!s.empty() && (s.front() == '+' || s.front() == '-')) return Parsed::not_a_number;
  }
  if (s.empty()) return Parsed::not_a_number;
  const char* end = s.data() + s.size();
  auto [p, ec] = std::from_chars(s.data(), end, out, std::chars_format::general);
  if (p != end) return Parsed::not_a_number;
  if (ec == std::errc::result_out_of_range) return Parsed::overflow;
  if (ec != std::errc()) return Parsed::not_a_number;
  if (!std::isfinite(out)) return Parsed::not_finite;  // "inf", "nan" without the YAML dot
  return Parsed::ok;
}

bool parse_integer(std::string_view s, long long& out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty() || s.front() == '+') return false;
  const char* end = s.data() + s.size();
  auto [p, ec] = std::from_chars(s.data(), end, out);
  return ec == std::errc() && p == end;
}

// Screens the raw text before yaml-cpp runs. Encoding problems and control
// characters make a parse meaningless (`out`). Tabs at the start of a line
// are collected apart (`tabs`): YAML allows them in flow context and in
// continued plain scalars, so they only explain a syntax error on their line
// (yaml-cpp's "illegal map value" is the usual one). Columns count bytes,
// like yaml-cpp's marks.
void screen_text(std::string_view text, std::vector<ConfigIssue>& out, std::vector<ConfigIssue>& tabs) {
  if (text.size() >= 2 && ((text[0] == '\xFF' && text[1] == '\xFE') || (text[0] == '\xFE' && text[1] == '\xFF'))) {
    out.push_back({"", 1, 1, "the file is UTF-16 text: save it as UTF-8"});
    return;
  }
  if (text.find('\0') != std::string_view::npos) {
    out.push_back({"", 0, 0, "the file is binary, not YAML text"});
    return;
  }
  std::size_t start = 0;
  if (text.substr(0, 3) == "\xEF\xBB\xBF") start = 3;  // a UTF-8 byte-order mark is allowed

  int line = 1;
  std::size_t line_start = start;
  std::size_t bad_bytes = 0, controls = 0;
  for (std::size_t i = start; i < text.size();) {
    // One line at a time: first its indentation, then its bytes.
    const std::size_t eol = std::min(text.find('\n', i), text.size());
    const std::string_view l = text.substr(i, eol - i);
    const std::size_t indent = l.find_first_not_of(" \t");
    const std::size_t tab = l.substr(0, indent).find('\t');
    if (tab != std::string_view::npos)
      tabs.push_back({"", line, static_cast<int>(tab + 1), "tab in the indentation: YAML indents with spaces only"});
    for (std::size_t j = 0; j < l.size();) {
      const unsigned char c = static_cast<unsigned char>(l[j]);
      const int column = static_cast<int>(i + j - line_start + 1);
      if (c < 0x80) {
        if ((c < 0x20 && c != '\t' && c != '\r') || c == 0x7F) {
          if (controls++ == 0)
            out.push_back({"", line, column, fmt::format("control character 0x{:02X}: not YAML text", c)});
        }
        ++j;
        continue;
      }
      const std::size_t n = utf8_length(l, j);
      if (n == 0) {
        if (bad_bytes++ == 0)
          out.push_back({"", line, column, fmt::format("byte 0x{:02X} is not UTF-8: save the file as UTF-8", c)});
        ++j;
      } else {
        j += n;
      }
    }
    i = eol + 1;
    line_start = i;
    ++line;
  }
  if (bad_bytes > 1 && !out.empty())
    out.push_back({"", 0, 0, fmt::format("{} bytes in all are not UTF-8", bad_bytes)});
  if (controls > 1) out.push_back({"", 0, 0, fmt::format("{} control characters in all", controls)});
}

// A key as it appears in a key path: as written when it is a plain name,
// quoted otherwise (so "a.b" or "x y" cannot be misread as a path).
std::string key_in_path(const std::string& key) {
  const bool plain = !key.empty() && key.size() <= 60 && std::all_of(key.begin(), key.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  });
  return plain ? key : quoted_value(key, 40);
}

// Long key paths (deep nesting) are cut for the message.
std::string short_path(const std::string& path) { return path.size() <= 120 ? path : path.substr(0, 120) + "..."; }

// Thrown from inside the yaml-cpp parser to stop it descending further.
struct TooDeep {
  YAML::Mark mark;
  std::string path;
};

// Thrown when yaml-cpp 0.7 starts a document where the last one started: on
// a stray ',' (also ']' or '}' in some places) at the top level,
// Parser::HandleNextDocument reports an empty document without consuming the
// token, forever. Found by fuzz/config_fuzzer.cpp.
struct Stuck {
  YAML::Mark mark;
};

// Walks the parser's event stream with a stack of open maps and lists, so
// each node has its key path. Aliases are events here, not expanded trees,
// so a document built to explode under expansion costs nothing.
class StructureCheck : public YAML::EventHandler {
 public:
  struct Found {
    std::string path;
    YAML::Mark mark;
    std::string message;
  };
  std::vector<Found> found;
  int documents = 0;
  std::set<int> wanted_lines;            // 1-based lines whose key path is wanted
  std::map<int, std::string> line_paths; // line -> path of its first node

  // Where the parser is: the open collection and, in a map, the pending key.
  std::string context() const {
    if (stack_.empty()) return {};
    const Frame& top = stack_.back();
    return top.is_map && !top.expect_key ? join(top.path, top.key) : top.path;
  }

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (documents > 0 && mark.pos == last_document_pos_) throw Stuck{mark};
    last_document_pos_ = mark.pos;
    if (++documents == 2)
      found.push_back({"", mark, "a second YAML document ('---'): a mission file holds exactly one"});
  }
  void OnDocumentEnd() override { stack_.clear(); }
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { node(mark, "~", false, false); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { node(mark, std::nullopt, false, false); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t, const std::string& value) override {
    node(mark, value, false, false);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    node(mark, std::nullopt, true, false);
  }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    node(mark, std::nullopt, true, true);
  }
  void OnSequenceEnd() override { pop(); }
  void OnMapEnd() override { pop(); }

 private:
  struct Frame {
    bool is_map = false;
    bool expect_key = true;
    std::size_t index = 0;
    std::string path, key;
    std::map<std::string, int> keys;  // key -> 1-based line of its first use
  };

  static std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

  // `scalar` is the text of a scalar key; nullopt for a key that is an alias
  // or a collection, which takes no part in the duplicate check.
  void node(const YAML::Mark& mark, const std::optional<std::string>& scalar, bool collection, bool is_map) {
    std::string path;
    if (!stack_.empty()) {
      Frame& top = stack_.back();
      if (!top.is_map) {
        path = top.path + "[" + std::to_string(top.index++) + "]";
      } else if (top.expect_key) {
        top.expect_key = false;
        top.key = scalar && !collection ? key_in_path(*scalar) : "?";
        path = join(top.path, top.key);
        if (scalar && !collection) {
          auto [it, fresh] = top.keys.emplace(*scalar, mark.line + 1);
          if (!fresh)
            found.push_back({path, mark, fmt::format("duplicate key {} (first given at line {}): each key may appear "
                                                     "once in a map",
                                                     quoted_value(*scalar), it->second)});
        }
      } else {
        top.expect_key = true;
        path = join(top.path, top.key);
      }
    }
    if (wanted_lines.count(mark.line + 1)) line_paths.emplace(mark.line + 1, path);
    if (!collection) return;
    if (static_cast<int>(stack_.size()) >= kMaxConfigNesting) throw TooDeep{mark, short_path(path)};
    Frame f;
    f.is_map = is_map;
    f.path = std::move(path);
    stack_.push_back(std::move(f));
  }

  void pop() {
    if (!stack_.empty()) stack_.pop_back();
  }

  std::vector<Frame> stack_;
  int last_document_pos_ = -1;
};

}  // namespace

namespace {
// Appends `text` with control characters and non-UTF-8 bytes escaped, up to
// about max_bytes; returns how much of `text` it took.
std::size_t append_escaped(std::string& out, std::string_view text, std::size_t max_bytes) {
  const std::size_t limit = out.size() + max_bytes;
  std::size_t i = 0;
  for (; i < text.size() && out.size() < limit;) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7F) {
      out += static_cast<char>(c);
      ++i;
    } else if (c == '\n') {
      out += "\\n";
      ++i;
    } else if (c == '\t') {
      out += "\\t";
      ++i;
    } else if (const std::size_t n = c >= 0x80 ? utf8_length(text, i) : 0; n > 0) {
      out.append(text.substr(i, n));
      i += n;
    } else {
      out += fmt::format("\\x{:02X}", c);
      ++i;
    }
  }
  return i;
}

// yaml-cpp's messages can quote the raw byte it choked on ("unknown escape
// character: \x04" at the end of the input).
std::string syntax_message(const std::string& msg) {
  std::string out = "YAML syntax error: ";
  append_escaped(out, msg, 200);
  return out;
}
}  // namespace

std::string did_you_mean(const std::string& word, const std::vector<std::string>& names) {
  std::string best;
  if (word.size() > 64) return best;  // no slip of a name; and bounds the work on hostile files
  std::size_t best_distance = 3;
  for (const std::string& name : names) {
    if (name.rfind(word, 0) == 0 && !word.empty()) return name;  // a prefix
    // Levenshtein distance, one row at a time.
    std::vector<std::size_t> row(name.size() + 1);
    for (std::size_t j = 0; j <= name.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= word.size(); ++i) {
      std::size_t diagonal = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= name.size(); ++j) {
        const std::size_t up = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (word[i - 1] == name[j - 1] ? 0 : 1)});
        diagonal = up;
      }
    }
    if (row[name.size()] < best_distance) {
      best_distance = row[name.size()];
      best = name;
    }
  }
  return best;
}

std::string did_you_mean_suffix(const std::string& word, const std::vector<std::string>& names) {
  const std::string guess = did_you_mean(word, names);
  return guess.empty() ? std::string() : " (did you mean '" + guess + "'?)";
}

std::string quoted_value(std::string_view text, std::size_t max_bytes) {
  std::string out = "'";
  const std::size_t taken = append_escaped(out, text, max_bytes);
  if (taken < text.size()) out += fmt::format("...' ({} bytes)", text.size());
  else out += "'";
  return out;
}

ConfigError::ConfigError(std::string file, std::vector<ConfigIssue> issues)
    : std::runtime_error(format_issues(file, issues)), file_(std::move(file)), issues_(std::move(issues)) {}

bool Range::contains(double x) const {
  if (!std::isfinite(x)) return false;
  if (min && (min_exclusive ? !(x > *min) : !(x >= *min))) return false;
  if (max && (max_exclusive ? !(x < *max) : !(x <= *max))) return false;
  return true;
}

std::string Range::describe() const {
  const std::string u = unit.empty() ? "" : " " + unit;
  if (min && max && !min_exclusive && !max_exclusive)
    return fmt::format("between {} and {}{}", format_number(*min), format_number(*max), u);
  if (min && max)
    return fmt::format("{} {} and {} {}{}", min_exclusive ? ">" : ">=", format_number(*min), max_exclusive ? "<" : "<=",
                       format_number(*max), u);
  if (min) return fmt::format("{} {}{}", min_exclusive ? ">" : ">=", format_number(*min), u);
  if (max) return fmt::format("{} {}{}", max_exclusive ? "<" : "<=", format_number(*max), u);
  return "a finite number" + u;
}

std::string file_kind(ConfigReader& reader) {
  return read_guarded(reader, [](ConfigReader& r) {
    ConfigMap root = r.root();
    if (!root.node().IsMap() || !root.has("kind")) return std::string("launch");
    std::string kind = root.string("kind");
    r.throw_if_errors();
    return kind;
  });
}

ConfigReader::ConfigReader(const std::string& file) : file_(file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw ConfigError(file, {{"", 0, 0, "is a directory, not a mission file"}});
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(file, {{"", 0, 0, "cannot open the file"}});
  // Read one byte past the limit, so a larger file (or an endless device)
  // is refused without reading it all.
  std::string text(kMaxConfigBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (in.bad()) throw ConfigError(file, {{"", 0, 0, "cannot read the file"}});
  parse(text);
}

ConfigReader::ConfigReader(FromText, const std::string& text, const std::string& name) : file_(name) { parse(text); }

ConfigReader::ConfigReader(FromDocument, YAML::Node document, std::string text, std::string name)
    : file_(std::move(name)), text_(std::move(text)), document_(std::move(document)) {
  if (!document_.IsMap()) fail_now();
}

void ConfigReader::parse(const std::string& text) {
  text_ = text;
  if (text.size() > kMaxConfigBytes)
    throw ConfigError(file_, {{"", 0, 0, fmt::format("the file is larger than {} bytes: not a mission file", kMaxConfigBytes)}});
  std::vector<ConfigIssue> screened, tabs;
  screen_text(text, screened, tabs);
  if (!screened.empty()) throw ConfigError(file_, std::move(screened));

  StructureCheck check;
  for (const auto& t : tabs) check.wanted_lines.insert(t.line);
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    // A second document is an error already: no need to read on.
    while (check.documents < 2 && parser.HandleNextDocument(check)) {
    }
  } catch (const Stuck& stuck) {
    const std::size_t pos = stuck.mark.pos >= 0 ? static_cast<std::size_t>(stuck.mark.pos) : text.size();
    const std::string what = pos < text.size() ? " " + quoted_value(text.substr(pos, 1)) : "";
    throw ConfigError(file_, {{"", stuck.mark.line + 1, stuck.mark.column + 1,
                               "YAML syntax error: unexpected" + what + " outside a list or map"}});
  } catch (const TooDeep& deep) {
    throw ConfigError(file_, {{deep.path, deep.mark.line + 1, deep.mark.column + 1,
                               fmt::format("maps and lists nested more than {} deep", kMaxConfigNesting)}});
  } catch (const YAML::Exception& e) {
    // A tab in the indentation of the failing line is the cause; saying so
    // is clearer than yaml-cpp's message.
    for (auto t : tabs) {
      if (t.line != e.mark.line + 1) continue;
      auto it = check.line_paths.find(t.line);
      t.key_path = it != check.line_paths.end() ? it->second : short_path(check.context());
      throw ConfigError(file_, {t});
    }
    throw ConfigError(file_, {{short_path(check.context()), e.mark.line + 1, e.mark.column + 1, syntax_message(e.msg)}});
  }
  for (const auto& f : check.found) add(f.path, f.mark.line + 1, f.mark.column + 1, f.message);

  try {
    document_ = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(file_, {{"", e.mark.line + 1, e.mark.column + 1, syntax_message(e.msg)}});
  }
  if (!document_.IsMap()) {
    add("", 1, 1, document_.IsNull() ? "the file is empty: expected a mission map"
                                     : "expected a map of mission sections at the top level, got " + node_text(document_));
    fail_now();
  }
}

void ConfigReader::fail_now() const {
  throw_if_errors();
  throw ConfigError(file_, {{"", 0, 0, "cannot read the file"}});
}

ConfigMap ConfigReader::root() { return ConfigMap(*this, document_, ""); }

void ConfigReader::add(const std::string& key_path, const YAML::Node& where, const std::string& message) {
  const YAML::Mark mark = where.IsDefined() ? where.Mark() : YAML::Mark::null_mark();
  add(key_path, mark.line >= 0 ? mark.line + 1 : 0, mark.column >= 0 ? mark.column + 1 : 0, message);
}

void ConfigReader::add(const std::string& key_path, int line, int column, const std::string& message) {
  paths_with_issues_.insert(key_path);
  ConfigIssue issue{key_path, line, column, message};
  for (const auto& i : issues_)
    if (i.key_path == issue.key_path && i.line == line && i.column == column && i.message == message) return;
  if (issues_.size() >= kMaxConfigIssues) {
    ++dropped_;
    return;
  }
  issues_.push_back(std::move(issue));
}

void ConfigReader::warn(const std::string& key_path, const YAML::Node& where, const std::string& message) {
  std::string at = file_;
  if (where.IsDefined() && where.Mark().line >= 0) at += fmt::format(":{}:{}", where.Mark().line + 1, where.Mark().column + 1);
  warnings.push_back(fmt::format("{}: {}: {}", at, key_path.empty() ? "(document)" : key_path, message));
}

bool ConfigReader::has_issue_at(const std::string& key_path) const {
  // An issue at the path itself or anywhere below it (a.b, a[0]).
  for (auto it = paths_with_issues_.lower_bound(key_path); it != paths_with_issues_.end(); ++it) {
    if (it->compare(0, key_path.size(), key_path) != 0) break;
    if (it->size() == key_path.size() || (*it)[key_path.size()] == '.' || (*it)[key_path.size()] == '[') return true;
  }
  return false;
}

void ConfigReader::throw_if_errors() const {
  if (issues_.empty() && dropped_ == 0) return;
  // In file order, so the list reads top to bottom; issues without a line
  // (whole-model checks) come last.
  std::vector<ConfigIssue> sorted = issues_;
  std::stable_sort(sorted.begin(), sorted.end(), [](const ConfigIssue& a, const ConfigIssue& b) {
    const auto key = [](const ConfigIssue& i) { return std::pair(i.line > 0 ? i.line : 1 << 30, i.column); };
    return key(a) < key(b);
  });
  if (dropped_ > 0) sorted.push_back({"", 0, 0, fmt::format("... and {} more errors", dropped_)});
  throw ConfigError(file_, std::move(sorted));
}

ConfigMap::ConfigMap(ConfigReader& reader, YAML::Node node, std::string path)
    : reader_(reader), node_(std::move(node)), path_(std::move(path)) {}

YAML::Node ConfigMap::child(const std::string& key) const {
  const YAML::Node& n = node_;
  return n[key];
}

bool ConfigMap::has(const std::string& key) const {
  if (!node_.IsMap()) return false;
  const YAML::Node n = child(key);
  return n.IsDefined() && !n.IsNull();
}

bool ConfigMap::valid(const std::string& key) const { return !reader_.has_issue_at(key.empty() ? path_ : child_path(key)); }

std::string ConfigMap::child_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

void ConfigMap::error(const std::string& key, const std::string& message) {
  if (!key.empty() && node_.IsMap() && child(key).IsDefined()) {
    reader_.add(child_path(key), child(key), message);
  } else {
    reader_.add(key.empty() ? path_ : child_path(key), node_, message);
  }
}

void ConfigMap::warning(const std::string& key, const std::string& message) {
  if (!key.empty() && node_.IsMap() && child(key).IsDefined()) reader_.warn(child_path(key), child(key), message);
  else reader_.warn(key.empty() ? path_ : child_path(key), node_, message);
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
  const YAML::Node n = child(key);
  double x = 0.0;
  const Parsed p = n.IsScalar() ? parse_number(n.Scalar(), x) : Parsed::not_a_number;
  switch (p) {
    case Parsed::not_a_number:
      error(key, "expected a number (" + range.describe() + "), got " + node_text(n));
      return std::nullopt;
    case Parsed::not_finite:
      error(key, "expected a finite number (" + range.describe() + "), got " + node_text(n));
      return std::nullopt;
    case Parsed::overflow:
      error(key, "value " + node_text(n) + " is beyond the range of a double: must be " + range.describe());
      return std::nullopt;
    case Parsed::ok: break;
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
  const YAML::Node n = child(key);
  long long v = 0;
  if (!n.IsScalar() || !parse_integer(n.Scalar(), v) || v < min || v > max) {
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
  const YAML::Node n = child(key);
  try {
    if (n.IsScalar()) return n.as<bool>();
  } catch (const YAML::Exception&) {
  }
  error(key, "expected true or false, got " + node_text(n));
  return fallback.value_or(false);
}

bool ConfigMap::text_ok(const std::string& path, const YAML::Node& n, const std::string& what) {
  // Quoted YAML scalars may spell any byte with escapes ("\x00", "\uD800"),
  // so the screened file text does not make a value printable by itself.
  const std::string& s = n.Scalar();
  std::string problem;
  if (s.size() > kMaxTextLength) {
    problem = fmt::format("is {} bytes long; at most {} are allowed", s.size(), kMaxTextLength);
  } else {
    for (std::size_t i = 0; i < s.size() && problem.empty();) {
      const unsigned char c = static_cast<unsigned char>(s[i]);
      if (c < 0x20 || c == 0x7F) problem = "holds a control character or line break";
      const std::size_t len = c >= 0x80 ? utf8_length(s, i) : 1;
      if (len == 0) problem = "is not valid UTF-8";
      i += std::max<std::size_t>(len, 1);
    }
  }
  if (problem.empty()) return true;
  reader_.add(path, n, fmt::format("{} {} {}: expected one line of text", what, quoted_value(s), problem));
  return false;
}

std::string ConfigMap::string(const std::string& key, std::optional<std::string> fallback) {
  if (!has(key)) {
    if (fallback) return *fallback;
    error(key, "missing required key (a string)");
    return {};
  }
  const YAML::Node n = child(key);
  if (!n.IsScalar()) {
    error(key, "expected a string, got " + node_text(n));
    return fallback.value_or("");
  }
  if (!text_ok(child_path(key), n, "the value")) return fallback.value_or("");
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
  const YAML::Node n = child(key);
  if (n.IsScalar() && std::find(allowed.begin(), allowed.end(), n.Scalar()) != allowed.end()) return n.Scalar();
  error(key, "expected one of: " + list + "; got " + node_text(n) + (n.IsScalar() ? did_you_mean_suffix(n.Scalar(), allowed) : ""));
  return fallback.value_or(allowed.front());
}

std::vector<std::string> ConfigMap::string_list(const std::string& key, bool required) {
  std::vector<std::string> out;
  if (!has(key)) {
    if (required) error(key, "missing required key (a list of names)");
    return out;
  }
  const YAML::Node n = child(key);
  if (n.IsScalar()) {
    if (!text_ok(child_path(key), n, "the name")) return out;
    return {n.Scalar()};
  }
  if (!n.IsSequence()) {
    error(key, "expected a list of names, got " + node_text(n));
    return out;
  }
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string p = child_path(key) + "[" + std::to_string(i) + "]";
    if (!n[i].IsScalar()) {
      reader_.add(p, n[i], "expected a name, got " + node_text(n[i]));
      continue;
    }
    if (text_ok(p, n[i], "the name")) out.push_back(n[i].Scalar());
  }
  return out;
}

std::optional<ConfigMap> ConfigMap::map(const std::string& key, bool required) {
  if (!has(key)) {
    if (required) error(key, "missing required section");
    return std::nullopt;
  }
  const YAML::Node n = child(key);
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
  const YAML::Node n = child(key);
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
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    if (!it->first.IsScalar()) {
      reader_.add(child_path("?"), it->first, "a key must be a name, got " + node_text(it->first));
      continue;
    }
    const std::string& key = it->first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      reader_.add(child_path(key_in_path(key)), it->first,
                  "unknown key" + did_you_mean_suffix(key, allowed) + " (allowed here: " + list + ")");
    }
  }
}

}  // namespace ascentopt::problems
