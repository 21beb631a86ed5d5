#include "app/study_mpi.hpp"

#include <cstdlib>
#include <string>

#include "app/study_command.hpp"

#ifdef ASCENTOPT_HAVE_MPI
#include <fmt/format.h>
#include <mpi.h>

#include <atomic>
#include <csignal>
#include <optional>

#include "problems/common/config_reader.hpp"
#include "problems/study/study_plots.hpp"
#include "problems/study/study_runner.hpp"
#endif

namespace ascentopt::app {

int mpi_world_size() {
#ifdef ASCENTOPT_HAVE_MPI
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"}) {
    const char* v = std::getenv(name);
    if (v && *v) {
      const int n = std::atoi(v);
      if (n > 0) return n;
    }
  }
#endif
  return 1;
}

#ifndef ASCENTOPT_HAVE_MPI
int run_study_on_ranks(const StudyCommand&) { return 2; }
#else

namespace {

// Tags: a case for slot k is kTagTask + 2k, its result kTagResult + 2k.
constexpr int kTagTask = 1, kTagResult = 2, kTagStop = 9;

// Debian's sequential MUMPS (linked through Ipopt) defines its own dummy
// MPI_Init, MPI_Comm_rank, MPI_Finalize and MPI_Wtime, which come before
// libmpi's in the symbol lookup: MPI_Comm_rank would say rank 0 on every
// rank. The profiling names (the standard's PMPI_ interface) reach OpenMPI.
int world_rank() {
  int rank = 0;
  PMPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}
void finalize() { PMPI_Finalize(); }

void send_bytes(const std::string& bytes, int rank, int tag) {
  MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_CHAR, rank, tag, MPI_COMM_WORLD);
}
std::string receive_bytes(int rank, int tag, MPI_Status& status) {
  int count = 0;
  MPI_Get_count(&status, MPI_CHAR, &count);
  std::string bytes(static_cast<std::size_t>(count), '\0');
  MPI_Recv(bytes.data(), count, MPI_CHAR, rank, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return bytes;
}

// One of a rank's two case slots, seen from the coordinator. Each rank
// other than 0 holds up to two cases (the second queued in MPI while it runs
// the first), so it never waits for the coordinator, which checks the ranks
// at most every millisecond; results come back on the slot's tag.
class RankWorker final : public problems::CaseWorker {
 public:
  RankWorker(int rank, int slot) : rank_(rank), slot_(slot) {}
  void start(const problems::CaseTask& t) override {
    send_bytes(problems::encode_task(t), rank_, kTagTask + 2 * slot_);
    busy_ = true;
  }
  std::optional<problems::CaseOutcome> poll() override {
    if (!busy_) return std::nullopt;
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(rank_, result_tag(), MPI_COMM_WORLD, &flag, &status);
    if (!flag) return std::nullopt;
    busy_ = false;
    return problems::decode_outcome(receive_bytes(rank_, result_tag(), status));
  }
  void stop() override {
    if (stopped_) return;
    stopped_ = true;
    // A rank still busy finishes its case first (MPI has no cancel); its
    // result is received and dropped. Slot 0 tells the rank to stop: after
    // any case of slot 1 queued before it, whose result slot 1 drains.
    if (busy_) {
      MPI_Status status;
      MPI_Probe(rank_, result_tag(), MPI_COMM_WORLD, &status);
      (void)receive_bytes(rank_, result_tag(), status);
      busy_ = false;
    }
    if (slot_ == 0) send_bytes(std::string(), rank_, kTagStop);
  }

 private:
  int result_tag() const { return kTagResult + 2 * slot_; }
  int rank_, slot_;
  bool busy_ = false, stopped_ = false;
};

void serve_cases(const problems::StudySpec& spec, const std::vector<problems::StudyCase>& cases) {
  for (;;) {
    MPI_Status status;
    MPI_Probe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &status);
    const std::string bytes = receive_bytes(0, status.MPI_TAG, status);
    if (status.MPI_TAG == kTagStop) return;
    const int slot = (status.MPI_TAG - kTagTask) / 2;
    const problems::CaseTask t = problems::decode_task(bytes);
    const problems::CaseOutcome o = problems::run_study_case(spec, cases.at(static_cast<std::size_t>(t.index)),
                                                             t.warm.empty() ? nullptr : &t.warm);
    send_bytes(problems::encode_outcome(o), 0, kTagResult + 2 * slot);
  }
}

std::atomic<bool> ranks_interrupted{false};
void on_rank_interrupt(int) { ranks_interrupted.store(true); }

// Every rank agrees whether to go on: the largest code of any rank.
int agree(int code) {
  int worst = 0;
  MPI_Allreduce(&code, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return worst;
}

int coordinate(const StudyCommand& cmd, const problems::StudySpec& spec, const std::vector<problems::StudyCase>& cases,
               int size) {
  std::optional<problems::StudyFolder> folder;
  int code = 0;
  try {
    prepare_output_dir(cmd.out_dir);
    folder = problems::open_study_folder(spec, cases, cmd.out_dir);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: --out: {}\n", e.what());
    code = 2;
  }
  if (agree(code) != 0) return 2;
  std::vector<std::unique_ptr<problems::CaseWorker>> workers;
  workers.push_back(problems::thread_worker(spec, cases));  // rank 0's own share
  for (int slot = 0; slot < 2; ++slot)
    for (int r = 1; r < size; ++r) workers.push_back(std::make_unique<RankWorker>(r, slot));
  std::signal(SIGINT, on_rank_interrupt);
  std::signal(SIGTERM, on_rank_interrupt);
  problems::StudyRunOptions options;
  options.out_dir = cmd.out_dir;
  options.interrupted = &ranks_interrupted;
  const problems::StudyRunSummary s = problems::run_study(spec, cases, *folder, workers, options);
  fmt::print("MPI: {} ranks (rank 0 coordinates and runs cases on a thread)\n", size);
  print_study_outcome(spec, s, cmd.out_dir);
  if (cmd.plots && !s.interrupted)
    for (const std::string& png : problems::plot_study(cmd.out_dir, problems::plot_request(spec))) fmt::print("plot: {}\n", png);
  return s.interrupted ? 130 : 0;
}

}  // namespace

int run_study_on_ranks(const StudyCommand& cmd) {
  int provided = 0;
  PMPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  const int rank = world_rank();
  int size = 1;
  PMPI_Comm_size(MPI_COMM_WORLD, &size);
  int code = 0;
  std::optional<problems::StudySpec> spec;
  std::string message;
  // Every rank reads the study (the same file, as a cluster's shared
  // folder holds it); rank 0 says what is wrong.
  try {
    spec = problems::read_study(cmd.config);
  } catch (const problems::ConfigError& e) {
    message = e.what();
    code = 2;
  } catch (const std::exception& e) {
    message = e.what();
    code = 2;
  }
  if (agree(code) != 0) {
    if (rank == 0) fmt::print(stderr, "error: {}\n", message.empty() ? "another rank could not read the study" : message);
    finalize();
    return 2;
  }
  const std::vector<problems::StudyCase> cases = problems::study_cases(*spec);
  if (rank == 0) {
    code = coordinate(cmd, *spec, cases, size);
  } else {
    if (agree(0) == 0) serve_cases(*spec, cases);
    else code = 2;
  }
  finalize();
  return code;
}

#endif

}  // namespace ascentopt::app
