// libFuzzer target: problems::load_mission_from_string on arbitrary bytes.
// The contract under test (docs/config.md, errors): any input gives a mission or a
// ConfigError, never a crash, a hang or another exception, and every
// reported issue is one clean printable line. Anything else aborts, which
// libFuzzer records as a crash (build-fuzz/artifacts/); fixed inputs are
// kept in fuzz/regressions/ and replayed by tests/app/bad_configs_test.cpp.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "problems/ascent/mission_config.hpp"

namespace {

using ascentopt::problems::ConfigError;

void require(bool ok) {
  if (!ok) std::abort();
}

bool printable(const std::string& s) {
  for (char c : s)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) return false;
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto loaded = ascentopt::problems::load_mission_from_string(text, "fuzz.yaml");
    require(!loaded.mission.vehicle.stages.empty() && !loaded.mission.vehicle.phases.empty());
    for (const auto& w : loaded.warnings) require(printable(w));
  } catch (const ConfigError& e) {
    require(!e.issues().empty());
    for (const auto& i : e.issues()) {
      require(!i.message.empty() && printable(i.message) && printable(i.key_path));
      require(i.line >= 0 && i.column >= 0);
    }
  }
  return 0;
}
