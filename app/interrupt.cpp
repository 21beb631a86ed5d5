#include "app/interrupt.hpp"

#include <csignal>
#include <cstdlib>

#include "optim/ipopt_solver.hpp"

namespace ascentopt::app {

namespace {

void on_interrupt(int) { optim::request_solver_stop(); }

int interrupt_at_iteration = -1;
void raise_interrupt_at_iteration(int iteration) {
  if (iteration == interrupt_at_iteration) std::raise(SIGINT);
}

}  // namespace

void stop_solver_on_interrupt() {
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
}

void install_interrupt_injection() {
  const char* value = std::getenv("ASCENTOPT_INTERRUPT_AT_ITERATION");
  if (!value || !*value) return;
  char* end = nullptr;
  const long n = std::strtol(value, &end, 10);
  if (*end != '\0' || n < 0 || n > 1000000) return;
  interrupt_at_iteration = static_cast<int>(n);
  optim::set_iteration_observer(raise_interrupt_at_iteration);
}

}  // namespace ascentopt::app
