#pragma once
// Paths the tests need, injected by CMake.
#include <string>

namespace ascentopt::testing {
inline std::string source_path(const std::string& rel) { return std::string(ASCENTOPT_SOURCE_DIR) + "/" + rel; }
inline std::string shared_path(const std::string& rel) { return std::string(ASCENTOPT_SHARED_DIR) + "/" + rel; }
inline std::string binary_path() { return ASCENTOPT_BINARY; }
}  // namespace ascentopt::testing
