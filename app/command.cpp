#include "app/command.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <system_error>

namespace ascentopt::app {

namespace {

CLI::Validator number_at_least(double lo, bool inclusive, const std::string& words) {
  return CLI::Validator(
      [lo, inclusive, words](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0') return "Value " + text + " is not a number";
        if (!std::isfinite(v) || (inclusive ? v < lo : v <= lo)) return "Value " + text + " must be " + words;
        return {};
      },
      words, words);
}

}  // namespace

CLI::Validator positive_number() { return number_at_least(0.0, false, "a positive finite number"); }
CLI::Validator non_negative_number() { return number_at_least(0.0, true, "a finite number >= 0"); }

std::string did_you_mean(const std::string& word, const std::vector<std::string>& names) {
  std::string best;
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

void prepare_output_dir(const std::string& dir, const std::string& option) {
  if (dir.empty()) return;
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir, ec))
    throw UsageError(option + " " + dir + ": cannot create the folder" + (ec ? ": " + ec.message() : std::string()));
  const fs::path probe = fs::path(dir) / (".ascentopt_probe_" + std::to_string(::getpid()));
  bool written = false;
  {
    std::ofstream out(probe);
    written = out && (out << "probe\n") && out.flush();
  }
  fs::remove(probe, ec);
  if (!written) throw UsageError(option + " " + dir + ": cannot write a file in this folder");
}

}  // namespace ascentopt::app
