#pragma once
// The staging bookkeeping that the thesis-mission NLP (problems/ascent/) and
// the launch3d NLP share: the stages a phase drops become a mass jump into
// the next phase, and the propellant the dropped stages carried off unburned
// is counted from the stages themselves (loaded less burned), independently
// of the jumps the linkage rows impose, so that the lambda budget's
// P + UP + D + PL = 1 checks the jumps.
#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace ascentopt::problems {

// The mass jump into the next phase, gathered while a phase's drops are read.
class PendingDrop {
 public:
  // `who` names the optimiser in messages ("optimize", "launch3d").
  explicit PendingDrop(std::string who) : who_(std::move(who)) {}

  // A stage dropped at the end of plan phase `phase`: `mass_left` is what it
  // weighs after its fixed-length burns; `free_phase` the free-length plan
  // phase it burned in at `flow` kg/s (-1: none, or its burn is booked on a
  // state of its own). One that burned through an earlier free-length phase
  // is refused (UnsupportedMission naming vehicle.phases[phase].drop): the
  // jump cannot see that phase's length.
  void add(std::size_t phase, const std::string& stage_name, double mass_left, int free_phase, double flow);

  double mass() const { return mass_; }              // kg, constant part of the jump
  double per_second() const { return per_second_; }  // kg/s less per second of the phase that ends
  // A free first phase split by a fixed-length vertical rise: its stages
  // burned through the rise too, so the constant part counts it.
  void burned_for(double seconds) { mass_ -= per_second_ * seconds; }
  void clear() { mass_ = per_second_ = 0.0; }

 private:
  std::string who_;
  double mass_ = 0.0, per_second_ = 0.0;
};

// A stage that burned in a free-length phase cannot burn again later: its
// propellant bound there would depend on that phase's length. Throws
// UnsupportedMission naming vehicle.phases[phase].burn when free_phase >= 0.
void refuse_burn_after_free_phase(const std::string& who, std::size_t phase, const std::string& stage_name,
                                  int free_phase);

// Per stage group: its propellant, the NLP phases it burns in at a fixed
// flow, and the NLP phase after which it is dropped.
class StageLedger {
 public:
  // A stage group loaded with `propellant` kg; `slot` >= 0 when its burn is
  // booked on a state of the NLP (a variable-flow stage) rather than by flow
  // and duration. Returns its index.
  std::size_t add_stage(double propellant, int slot = -1);
  void burn(std::size_t stage, std::size_t nlp_phase, double flow);
  void drop(std::size_t stage, std::size_t after_nlp_phase);
  // A design optimum's load (optimize.design) in place of the configured one.
  void set_propellant(std::size_t stage, double propellant) { stages_.at(stage).propellant = propellant; }
  bool dropped(std::size_t stage) const { return stages_.at(stage).dropped; }
  std::size_t size() const { return stages_.size(); }

  // Kg the dropped stages carried off unburned, for the solution's phase
  // durations (the unit the flows are in) and, for a slot stage, the
  // propellant its state booked by the end of the phase it was dropped after.
  double dropped_propellant(const std::function<double(std::size_t nlp_phase)>& duration,
                            const std::function<double(int slot, std::size_t nlp_phase)>& slot_burned = {}) const;

 private:
  struct Stage {
    double propellant = 0.0;
    int slot = -1;
    std::vector<std::pair<std::size_t, double>> burns;  // NLP phase, flow
    bool dropped = false;
    std::size_t dropped_after = 0;
  };
  std::vector<Stage> stages_;
};

}  // namespace ascentopt::problems
