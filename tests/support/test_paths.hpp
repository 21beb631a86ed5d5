#pragma once
// Paths the tests need, injected by CMake, a scratch folder of the test
// process's own, and a way to run the binary.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

namespace ascentopt::testing {
inline std::string source_path(const std::string& rel) { return std::string(ASCENTOPT_SOURCE_DIR) + "/" + rel; }
// Reference data the tests compare against (tests/data/, each block with its source).
inline std::string test_data_path(const std::string& rel) { return source_path("tests/data/" + rel); }
inline std::string binary_path() { return ASCENTOPT_BINARY; }
// A whole file's text ("" when it cannot be read: the test's own checks fail).
inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A folder of this test process's own, made by mkdtemp under the system's
// temporary folder and removed when the process ends: two checkouts (or two
// ctest -j runs) testing at once never share a file name.
inline const std::filesystem::path& process_scratch_dir() {
  static const std::filesystem::path dir = [] {
    std::string pattern = (std::filesystem::temp_directory_path() / "ascentopt-test-XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed for " + pattern);
    static const std::string made = pattern;
    static const pid_t owner = getpid();
    std::atexit([] {
      if (getpid() != owner) return;  // a forked child leaves its parent's folder alone
      std::error_code ec;
      std::filesystem::remove_all(made, ec);
    });
    return std::filesystem::path(pattern);
  }();
  return dir;
}

// A path inside the process's scratch folder (nothing is created there; an
// earlier file of the same name is removed).
inline std::filesystem::path scratch_path(const std::string& name) {
  const std::filesystem::path p = process_scratch_dir() / name;
  std::error_code ec;
  std::filesystem::remove_all(p, ec);
  return p;
}

struct CommandResult {
  int code;            // exit status, -1 if it did not exit normally
  std::string output;  // stdout and stderr together
};

// Runs build/ascentopt with the given arguments.
inline CommandResult run(const std::string& args) {
  const std::string cmd = binary_path() + " " + args + " 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  std::string out;
  std::array<char, 4096> buf{};
  while (pipe && fgets(buf.data(), buf.size(), pipe.get())) out += buf.data();
  const int status = pclose(pipe.release());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}
}  // namespace ascentopt::testing
