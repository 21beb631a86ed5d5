#pragma once
// The `ipopt:` map of every optimize section (mission, 3-D launch and
// benchmark files): tolerances, iteration limit, print level, Hessian choice
// and free-form Ipopt options, with errors on the map's key paths.
#include "optim/ipopt_solver.hpp"
#include "problems/config_reader.hpp"

namespace ascentopt::problems {

void read_ipopt_section(ConfigMap& ip, optim::IpoptOptions& options);

}  // namespace ascentopt::problems
