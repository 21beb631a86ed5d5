// The 7-region atmosphere of core/ and a mission loaded by problems/, from
// the installed headers and libraries. Usage: ascentopt_consumer <mission.yaml>
#include <cstdio>

#include "core/atmosphere.hpp"
#include "problems/ascent/mission_config.hpp"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const ascentopt::core::AtmosphereModel atmosphere;  // seven_region, exact
  atmosphere.validate();
  const auto air = atmosphere.at(30000.0);
  const auto loaded = ascentopt::problems::load_mission(argv[1]);
  std::printf("density at 30 km: %.6g kg/m^3\n", air.density);
  std::printf("%s: %zu stages, liftoff mass %.1f kg\n", loaded.mission.name.c_str(),
              loaded.mission.vehicle.stages.size(), loaded.mission.vehicle.liftoff_mass());
  return 0;
}
