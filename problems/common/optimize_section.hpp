#pragma once
// The keys every optimize section shares (mission, 3-D launch and benchmark
// files): the transcription, the meshes and their refinement, the shooting
// integrator's tolerance, and the `ipopt:` map (tolerances, iteration limit,
// print level, Hessian choice, free-form Ipopt options). One reader, with
// errors on the section's key paths; each kind reads its own keys besides.
#include <string>
#include <vector>

#include "optim/ipopt_solver.hpp"
#include "optim/mesh_refinement.hpp"
#include "problems/common/config_reader.hpp"

namespace ascentopt::problems {

// The shared keys, for a section's only_keys list.
std::vector<std::string> solve_setting_keys();

// Reads the shared keys of an optimize section into st (its values are the
// kind's defaults). phases: the problem's phase count, for a per-phase
// `intervals` list.
void read_solve_settings(ConfigMap& optimize, optim::OcpSolveSettings& st, std::size_t phases);

void read_ipopt_section(ConfigMap& ip, optim::IpoptOptions& options);

}  // namespace ascentopt::problems
