#pragma once
// Running a study's cases: one coordinator hands cases to workers (this
// process, forked processes, a thread, or MPI ranks: app/study_mpi.cpp) as
// they become free (cases differ tenfold in cost), appends each finished
// row to DIR/results.csv in one write, and writes summary.json at the end.
// A case along a sweep waits for its neighbour and starts from its
// solution. A folder that holds part of the same study is resumed: its
// finished rows are kept and only the others run.
#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "problems/study/study.hpp"

namespace ascentopt::problems {

struct CaseTask {
  int index = 0;
  std::string warm;  // the predecessor's solution JSON; empty: a cold start
};
std::string encode_task(const CaseTask& task);
CaseTask decode_task(const std::string& bytes);
std::string encode_outcome(const CaseOutcome& outcome);
CaseOutcome decode_outcome(const std::string& bytes);

class CaseWorker {
 public:
  virtual ~CaseWorker() = default;
  virtual void start(const CaseTask& task) = 0;  // only when idle
  virtual std::optional<CaseOutcome> poll() = 0;  // without blocking: the outcome once the case is done
  virtual void stop() = 0;                        // no more cases; an unfinished one is abandoned
  // A file descriptor that becomes readable when the running case is done
  // (a process's pipe), for the coordinator to sleep on; -1: poll instead.
  virtual int ready_fd() const { return -1; }
};

// Runs a task in this process, inside start().
std::unique_ptr<CaseWorker> inline_worker(const StudySpec& spec, const std::vector<StudyCase>& cases);
// Runs each task on a thread of this process (one case at a time).
std::unique_ptr<CaseWorker> thread_worker(const StudySpec& spec, const std::vector<StudyCase>& cases);
// N forked processes, each running one case at a time: Ipopt and MUMPS
// keep no state shared between processes. Fork before any thread starts.
std::vector<std::unique_ptr<CaseWorker>> process_workers(const StudySpec& spec, const std::vector<StudyCase>& cases,
                                                         int count);

// A folder that is not this study's (UsageError in the app): a
// std::invalid_argument naming it.
class StudyFolderError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct StudyRunOptions {
  std::string out_dir;
  bool progress = false;                       // a progress line on stderr (a terminal)
  const std::atomic<bool>* interrupted = nullptr;  // set by a signal handler: stop dispatching
};

struct StudyRunSummary {
  std::size_t total = 0, resumed = 0, ran = 0, failed = 0;
  bool interrupted = false;
  double seconds = 0.0;
  nlohmann::json summary;  // summary.json as written
};

// Checks DIR for a study to resume (study.json, results.csv; a cut last
// line is dropped), or starts it; StudyFolderError when DIR holds another
// study's results.
struct StudyFolder {
  std::string dir;
  std::vector<bool> finished, succeeded;  // per case index
  std::size_t resumed = 0;
};
StudyFolder open_study_folder(const StudySpec& spec, const std::vector<StudyCase>& cases, const std::string& dir);

// Runs the cases not finished on the workers; writes summary.json (also
// when interrupted: the statistics of the rows so far).
StudyRunSummary run_study(const StudySpec& spec, const std::vector<StudyCase>& cases, StudyFolder& folder,
                          std::vector<std::unique_ptr<CaseWorker>>& workers, const StudyRunOptions& options);

}  // namespace ascentopt::problems
