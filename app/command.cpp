#include "app/command.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <system_error>

namespace ascentopt::app {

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
