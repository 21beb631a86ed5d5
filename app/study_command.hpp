#pragma once
// `ascentopt study STUDY.yaml --out DIR [--jobs N]`: a trade study
// (problems/study/study.hpp, docs/study.md) on the cores of this machine,
// or under `mpirun -n N` on MPI ranks (app/study_mpi.hpp).
#include <string>

#include "app/command.hpp"

namespace ascentopt::app {

struct StudyCommand : Command {
  explicit StudyCommand(CLI::App& app);
  int run() const override;
  std::string config, out_dir;
  int jobs = 0;  // 0: the number of cores
  bool plots = true;
};

}  // namespace ascentopt::app

#include "problems/study/study_runner.hpp"

namespace ascentopt::app {
// The console lines of a finished (or interrupted) study.
void print_study_outcome(const problems::StudySpec& spec, const problems::StudyRunSummary& summary, const std::string& dir);
}  // namespace ascentopt::app
