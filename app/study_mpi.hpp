#pragma once
// The study across MPI ranks: rank 0 reads the folder, hands out the cases
// one at a time as ranks become free (its own share on a thread), appends
// the rows and writes the summary; every other rank runs the cases it is
// sent. Built when CMake finds MPI (ASCENTOPT_WITH_MPI); the binary runs
// under mpirun only when the launcher's environment says so, so a plain
// `ascentopt study` never initialises MPI.
#include <string>

namespace ascentopt::app {

struct StudyCommand;

// The world size the launcher announces (OpenMPI, PMI); 1 outside mpirun
// or in a build without MPI.
int mpi_world_size();
// Runs the study on the ranks; the exit code for every rank.
int run_study_on_ranks(const StudyCommand& command);

}  // namespace ascentopt::app
