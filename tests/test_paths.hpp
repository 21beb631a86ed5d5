#pragma once
// Paths the tests need, injected by CMake, and a way to run the binary.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <memory>
#include <string>

namespace ascentopt::testing {
inline std::string source_path(const std::string& rel) { return std::string(ASCENTOPT_SOURCE_DIR) + "/" + rel; }
inline std::string shared_path(const std::string& rel) { return std::string(ASCENTOPT_SHARED_DIR) + "/" + rel; }
inline std::string binary_path() { return ASCENTOPT_BINARY; }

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
