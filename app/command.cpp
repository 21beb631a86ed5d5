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
