#pragma once
// A vehicle is a set of stages (mass elements, each optionally with engines)
// flown as a sequence of phases: each phase burns some stages' engines
// together (strap-on boosters with a core) and drops stages at its end.
#include <optional>
#include <string>
#include <vector>

#include "core/aero.hpp"
#include "core/propulsion.hpp"

namespace ascentopt::core {

enum class EngineKind { rocket, air_breather };

struct Engine {
  EngineKind kind = EngineKind::rocket;
  RocketEngine rocket;
  AirBreatherEngine air_breather;
};

struct Stage {
  std::string name;
  int count = 1;              // identical units (boosters); masses and engines are per unit
  double propellant_mass = 0;  // kg per unit
  double inert_mass = 0;       // kg per unit
  std::optional<Engine> engine;

  double total_propellant() const { return count * propellant_mass; }
  double total_inert() const { return count * inert_mass; }
};

// Hand-tuned wing-angle laws of the thesis (section 4.2.6, Appendix A).
enum class WingLaw {
  limiter,         // hold the wing angle; correct it only when the body angle leaves its limits
  track,           // rotate at a bounded rate toward a fixed angle (nose-over, AB climb angle)
  balance_weight,  // the angle whose lift balances the weight (constant-altitude AB leg)
  transition,      // AB-to-rocket: rise to a peak angle, then decay linearly to a hold angle
};

struct WingLeg {
  WingLaw law = WingLaw::limiter;
  double angle = 0.0;        // rad, track target
  double rate = 0.0;         // rad/s, rotation-rate bound
  double peak_angle = 0.0;   // rad, transition
  double hold_angle = 0.0;   // rad, transition
  double decay_time = 100.0; // s, transition
};

struct PhaseEnd {
  bool on_depletion = true;                    // any burning stage runs dry
  std::optional<double> duration;              // s after the phase starts
  std::optional<double> altitude_above;        // m
  std::optional<double> mach_above;
  std::optional<double> horizon_angle_below;   // rad: nose-over complete
  std::optional<double> horizon_angle_above;   // rad
  std::optional<double> speed_above;           // m/s: a velocity cut-off
};

struct Phase {
  std::string name;
  std::vector<std::size_t> burning;      // stage indices whose engines run
  std::vector<std::size_t> drop_at_end;  // stage indices jettisoned when the phase ends
  PhaseEnd end;
  WingLeg wing;
  std::optional<double> min_altitude;    // m: failure below it (thesis: "below transition altitude")
};

struct Vehicle {
  std::vector<Stage> stages;
  std::vector<Phase> phases;
  double payload_mass = 0.0;
  std::size_t circularisation_stage = 0;
  AeroGeometry geometry;
  double airbreather_body_factor = 1.0;  // eq 65, applied while an air-breather burns

  double liftoff_mass() const {
    double m = payload_mass;
    for (const auto& s : stages) m += s.total_propellant() + s.total_inert();
    return m;
  }
  double structural_mass() const {
    double m = 0.0;
    for (const auto& s : stages) m += s.total_inert();
    return m;
  }
  double propellant_mass() const {
    double m = 0.0;
    for (const auto& s : stages) m += s.total_propellant();
    return m;
  }
};

}  // namespace ascentopt::core
