#pragma once
#include <stdexcept>
#include <string>

namespace ascentopt::core {

// A model asked to evaluate outside its domain (negative altitude, Mach beyond
// a fit, NaN in a right-hand side). Carries the time and a printable state.
class ModelDomainError : public std::runtime_error {
 public:
  ModelDomainError(const std::string& what, double time_s = 0.0, std::string state = {})
      : std::runtime_error(what), time_s_(time_s), state_(std::move(state)) {}
  double time_s() const { return time_s_; }
  const std::string& state() const { return state_; }

 private:
  double time_s_;
  std::string state_;
};

}  // namespace ascentopt::core
