#pragma once
// Ctrl-C and SIGTERM during a solve: the solver stops at its next iteration
// and the command writes the best point (exit 1, status "user requested stop").
namespace ascentopt::app {

void stop_solver_on_interrupt();

// Fault injection for the tests of the interrupt path: with
// ASCENTOPT_INTERRUPT_AT_ITERATION=N the process sends itself SIGINT when an
// Ipopt solve reaches iteration N, so a test interrupts at a known point of
// the solve rather than after a timer.
void install_interrupt_injection();

}  // namespace ascentopt::app
