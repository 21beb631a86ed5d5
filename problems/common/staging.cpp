#include "problems/common/staging.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "problems/common/config_reader.hpp"

namespace ascentopt::problems {

void PendingDrop::add(std::size_t phase, const std::string& stage_name, double mass_left, int free_phase, double flow) {
  mass_ += mass_left;
  if (free_phase == static_cast<int>(phase)) {
    per_second_ += flow;  // less left to drop the longer it burned
  } else if (free_phase >= 0) {
    throw UnsupportedMission(fmt::format("vehicle.phases[{}].drop", phase),
                             fmt::format("{}: stage '{}' is dropped after a free-length phase", who_, stage_name));
  }
}

void refuse_burn_after_free_phase(const std::string& who, std::size_t phase, const std::string& stage_name,
                                  int free_phase) {
  if (free_phase < 0) return;
  throw UnsupportedMission(fmt::format("vehicle.phases[{}].burn", phase),
                           fmt::format("{}: stage '{}' burns after a free-length phase", who, stage_name));
}

std::size_t StageLedger::add_stage(double propellant, int slot) {
  stages_.push_back({propellant, slot, {}, false, 0});
  return stages_.size() - 1;
}

void StageLedger::burn(std::size_t stage, std::size_t nlp_phase, double flow) {
  stages_.at(stage).burns.emplace_back(nlp_phase, flow);
}

void StageLedger::drop(std::size_t stage, std::size_t after_nlp_phase) {
  Stage& s = stages_.at(stage);
  s.dropped = true;
  s.dropped_after = after_nlp_phase;
}

double StageLedger::dropped_propellant(const std::function<double(std::size_t)>& duration,
                                       const std::function<double(int, std::size_t)>& slot_burned) const {
  double total = 0.0;
  for (const Stage& s : stages_) {
    if (!s.dropped) continue;
    double burned = 0.0;
    if (s.slot >= 0) {
      if (!slot_burned) throw std::logic_error("StageLedger: a slot stage needs the slot's propellant");
      burned = slot_burned(s.slot, s.dropped_after);
    }
    for (const auto& [phase, flow] : s.burns) burned += flow * duration(phase);
    total += s.propellant - burned;
  }
  return total;
}

}  // namespace ascentopt::problems
