#include "problems/study/study_runner.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "problems/common/outputs.hpp"

namespace ascentopt::problems {

std::string encode_task(const CaseTask& t) { return nlohmann::json{{"index", t.index}, {"warm", t.warm}}.dump(); }

CaseTask decode_task(const std::string& bytes) {
  const nlohmann::json j = nlohmann::json::parse(bytes);
  return {j.at("index").get<int>(), j.at("warm").get<std::string>()};
}

std::string encode_outcome(const CaseOutcome& o) {
  nlohmann::json outputs = nlohmann::json::array();
  for (double v : o.outputs) outputs.push_back(std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr));
  return nlohmann::json{{"index", o.index}, {"ok", o.ok}, {"reason", o.reason}, {"outputs", outputs}, {"solution", o.solution}}
      .dump();
}

CaseOutcome decode_outcome(const std::string& bytes) {
  const nlohmann::json j = nlohmann::json::parse(bytes);
  CaseOutcome o;
  o.index = j.at("index").get<int>();
  o.ok = j.at("ok").get<bool>();
  o.reason = j.at("reason").get<std::string>();
  for (const auto& v : j.at("outputs")) o.outputs.push_back(v.is_null() ? std::numeric_limits<double>::quiet_NaN() : v.get<double>());
  o.solution = j.at("solution").get<std::string>();
  return o;
}

namespace {

const StudyCase& case_at(const std::vector<StudyCase>& cases, int index) { return cases.at(static_cast<std::size_t>(index)); }

class InlineWorker final : public CaseWorker {
 public:
  InlineWorker(const StudySpec& spec, const std::vector<StudyCase>& cases) : spec_(spec), cases_(cases) {}
  void start(const CaseTask& t) override {
    done_ = run_study_case(spec_, case_at(cases_, t.index), t.warm.empty() ? nullptr : &t.warm);
  }
  std::optional<CaseOutcome> poll() override {
    std::optional<CaseOutcome> out = std::move(done_);
    done_.reset();
    return out;
  }
  void stop() override {}

 private:
  const StudySpec& spec_;
  const std::vector<StudyCase>& cases_;
  std::optional<CaseOutcome> done_;
};

// A case on a thread of this process; the thread writes a byte to a pipe
// when it is done, so that the coordinator can sleep on it.
class ThreadWorker final : public CaseWorker {
 public:
  ThreadWorker(const StudySpec& spec, const std::vector<StudyCase>& cases) : spec_(spec), cases_(cases) {
    if (::pipe2(wake_, O_CLOEXEC) != 0) throw std::runtime_error("cannot create the study thread's pipe");
  }
  ~ThreadWorker() override {
    stop();
    ::close(wake_[0]);
    ::close(wake_[1]);
  }
  void start(const CaseTask& t) override {
    if (thread_.joinable()) thread_.join();
    finished_ = false;
    thread_ = std::thread([this, t] {
      result_ = run_study_case(spec_, case_at(cases_, t.index), t.warm.empty() ? nullptr : &t.warm);
      finished_.store(true, std::memory_order_release);
      const char byte = 1;
      (void)!::write(wake_[1], &byte, 1);
    });
  }
  std::optional<CaseOutcome> poll() override {
    if (!thread_.joinable() || !finished_.load(std::memory_order_acquire)) return std::nullopt;
    thread_.join();
    char byte = 0;
    (void)!::read(wake_[0], &byte, 1);
    return std::move(result_);
  }
  // A case cannot be abandoned mid-solve on a thread: the last one finishes.
  void stop() override {
    if (thread_.joinable()) thread_.join();
  }
  int ready_fd() const override { return wake_[0]; }

 private:
  const StudySpec& spec_;
  const std::vector<StudyCase>& cases_;
  std::thread thread_;
  std::atomic<bool> finished_{false};
  CaseOutcome result_;
  int wake_[2] = {-1, -1};
};

// Length-prefixed messages over a pipe.
bool write_all(int fd, const char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t k = ::write(fd, p, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    p += k;
    n -= static_cast<std::size_t>(k);
  }
  return true;
}
bool read_all(int fd, char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t k = ::read(fd, p, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    p += k;
    n -= static_cast<std::size_t>(k);
  }
  return true;
}
bool send_message(int fd, const std::string& m) {
  const std::uint64_t n = m.size();
  return write_all(fd, reinterpret_cast<const char*>(&n), sizeof n) && write_all(fd, m.data(), m.size());
}
std::optional<std::string> receive_message(int fd) {
  std::uint64_t n = 0;
  if (!read_all(fd, reinterpret_cast<char*>(&n), sizeof n) || n > (std::uint64_t{1} << 32)) return std::nullopt;
  std::string m(n, '\0');
  if (!read_all(fd, m.data(), n)) return std::nullopt;
  return m;
}

[[noreturn]] void child_loop(const StudySpec& spec, const std::vector<StudyCase>& cases, int task_fd, int result_fd) {
  // The coordinator handles Ctrl-C; a worker dies with it (also when it is
  // killed outright).
  ::signal(SIGINT, SIG_IGN);
  ::signal(SIGTERM, SIG_DFL);
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  // Fault injection for the test of a worker that dies in a case.
  const char* abort_at = std::getenv("ASCENTOPT_STUDY_ABORT_CASE");
  const int abort_case = abort_at && *abort_at ? std::atoi(abort_at) : -1;
  while (const std::optional<std::string> m = receive_message(task_fd)) {
    if (m->empty()) break;
    const CaseTask t = decode_task(*m);
    if (t.index == abort_case) std::abort();
    const CaseOutcome o = run_study_case(spec, case_at(cases, t.index), t.warm.empty() ? nullptr : &t.warm);
    if (!send_message(result_fd, encode_outcome(o))) break;
  }
  ::_exit(0);
}

struct ChildProcess {
  pid_t pid;
  int task_fd, result_fd;
};
ChildProcess spawn_child(const StudySpec& spec, const std::vector<StudyCase>& cases);

// A worker process; one that dies in a case (a crash in a model or the
// solver) reports that case failed and is replaced before its next case.
class ProcessWorker final : public CaseWorker {
 public:
  ProcessWorker(const StudySpec& spec, const std::vector<StudyCase>& cases, ChildProcess child)
      : spec_(spec), cases_(cases), pid_(child.pid), task_fd_(child.task_fd), result_fd_(child.result_fd) {}
  ~ProcessWorker() override { stop(); }
  void start(const CaseTask& t) override {
    if (pid_ <= 0) {
      const ChildProcess c = spawn_child(spec_, cases_);
      pid_ = c.pid;
      task_fd_ = c.task_fd;
      result_fd_ = c.result_fd;
    }
    index_ = t.index;
    busy_ = true;
    if (!send_message(task_fd_, encode_task(t))) died_ = true;  // poll reports it
  }
  std::optional<CaseOutcome> poll() override {
    if (!busy_) return std::nullopt;
    if (!died_) {
      pollfd p{result_fd_, POLLIN, 0};
      if (::poll(&p, 1, 0) <= 0) return std::nullopt;
      if (const std::optional<std::string> m = receive_message(result_fd_)) {
        busy_ = false;
        return decode_outcome(*m);
      }
    }
    // The process ended without the result: the case failed with it.
    CaseOutcome o;
    o.index = index_;
    o.outputs.assign(study_output_columns().size(), std::numeric_limits<double>::quiet_NaN());
    close_pipes();
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    o.reason = WIFSIGNALED(status) ? fmt::format("the case's worker process died: signal {} ({})", WTERMSIG(status), strsignal(WTERMSIG(status)))
                                   : fmt::format("the case's worker process died: exit status {}", WEXITSTATUS(status));
    pid_ = -1;
    busy_ = false;
    died_ = false;
    return o;
  }
  void stop() override {
    if (pid_ <= 0) return;
    if (busy_ || died_) ::kill(pid_, SIGKILL);  // an abandoned case
    else send_message(task_fd_, std::string());
    close_pipes();
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
  }
  int ready_fd() const override { return pid_ > 0 && !died_ ? result_fd_ : -1; }
  void close_pipes();

 private:
  const StudySpec& spec_;
  const std::vector<StudyCase>& cases_;
  pid_t pid_;
  int task_fd_, result_fd_;
  int index_ = -1;
  bool busy_ = false, died_ = false;
};

// The coordinator's own descriptors are closed in each child (all opened
// O_CLOEXEC, but fork does not exec): a child must not hold its siblings'
// pipes open, or a sibling that dies would never read as ended.
std::vector<int> coordinator_fds;

void ProcessWorker::close_pipes() {
  for (int fd : {task_fd_, result_fd_}) {
    ::close(fd);
    coordinator_fds.erase(std::remove(coordinator_fds.begin(), coordinator_fds.end(), fd), coordinator_fds.end());
  }
}

ChildProcess spawn_child(const StudySpec& spec, const std::vector<StudyCase>& cases) {
  int task[2], result[2];
  if (::pipe2(task, O_CLOEXEC) != 0 || ::pipe2(result, O_CLOEXEC) != 0)
    throw std::runtime_error("cannot create the study's worker pipes");
  ::signal(SIGPIPE, SIG_IGN);  // a worker that died: its pipe's write fails instead of killing the coordinator
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("cannot start a study worker process");
  if (pid == 0) {
    ::close(task[1]);
    ::close(result[0]);
    for (int fd : coordinator_fds) ::close(fd);
    child_loop(spec, cases, task[0], result[1]);
  }
  ::close(task[0]);
  ::close(result[1]);
  coordinator_fds.push_back(task[1]);
  coordinator_fds.push_back(result[0]);
  return {pid, task[1], result[0]};
}

// 64-bit FNV-1a: a fingerprint of the study and mission texts, to tell a
// folder of this study from another's.
std::string fingerprint(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return fmt::format("{:016x}", h);
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string solution_path(const std::string& dir, int index) { return fmt::format("{}/solutions/case_{}.json", dir, index); }

void append_row(const std::string& path, const std::string& row) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error("cannot append to " + path);
  // One write of a whole line: a kill leaves the file with every finished
  // row, or with a cut last line that a resume drops.
  const bool ok = write_all(fd, row.data(), row.size());
  ::close(fd);
  if (!ok) throw std::runtime_error("cannot append to " + path);
}

std::string duration_text(double s) {
  if (!std::isfinite(s)) return "?";
  if (s < 120) return fmt::format("{:.0f} s", s);
  if (s < 7200) return fmt::format("{:.0f} min", s / 60);
  return fmt::format("{:.1f} h", s / 3600);
}

}  // namespace

std::unique_ptr<CaseWorker> inline_worker(const StudySpec& spec, const std::vector<StudyCase>& cases) {
  return std::make_unique<InlineWorker>(spec, cases);
}

std::unique_ptr<CaseWorker> thread_worker(const StudySpec& spec, const std::vector<StudyCase>& cases) {
  return std::make_unique<ThreadWorker>(spec, cases);
}

std::vector<std::unique_ptr<CaseWorker>> process_workers(const StudySpec& spec, const std::vector<StudyCase>& cases,
                                                         int count) {
  std::vector<std::unique_ptr<CaseWorker>> out;
  for (int i = 0; i < count; ++i) out.push_back(std::make_unique<ProcessWorker>(spec, cases, spawn_child(spec, cases)));
  return out;
}

StudyFolder open_study_folder(const StudySpec& spec, const std::vector<StudyCase>& cases, const std::string& dir) {
  StudyFolder f;
  f.dir = dir;
  f.finished.assign(cases.size(), false);
  f.succeeded.assign(cases.size(), false);
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  const std::string results = dir + "/results.csv", study_json = dir + "/study.json";
  const nlohmann::json id = {{"format", "ascentopt study 1"},
                             {"study_fingerprint", fingerprint(spec.text)},
                             {"mission_fingerprint", fingerprint(spec.mission_text)},
                             {"cases", cases.size()},
                             {"header", results_header(spec)}};
  if (!fs::exists(results))
    for (const char* other : {"summary.json", "comparison.json", "trajectory.csv"})
      if (fs::exists(dir + "/" + other))
        throw StudyFolderError(dir + " holds another command's outputs (" + other + "): use another --out for the study");
  if (fs::exists(results)) {
    nlohmann::json have;
    try {
      have = nlohmann::json::parse(read_text(study_json));
    } catch (const nlohmann::json::exception&) {
      throw StudyFolderError(dir + " holds a results.csv without its study.json: not a study folder to resume; use another --out");
    }
    if (have != id)
      throw StudyFolderError(dir + " holds the results of a different study (or of this one before its study or mission "
                                   "file changed); use another --out, or remove the folder to start again");
    const std::string text = read_text(results);
    const StudyTable t = parse_results(text, results);
    if (t.complete_bytes < text.size()) fs::resize_file(results, t.complete_bytes);  // a line cut by a kill
    for (const StudyRow& r : t.rows) {
      if (r.index < 0 || static_cast<std::size_t>(r.index) >= cases.size() || f.finished[static_cast<std::size_t>(r.index)])
        continue;
      f.finished[static_cast<std::size_t>(r.index)] = true;
      f.succeeded[static_cast<std::size_t>(r.index)] = r.ok;
      ++f.resumed;
    }
  } else {
    write_file_atomically(study_json, id.dump(2) + "\n");
    write_file_atomically(results, results_header(spec));
  }
  if (spec.command == StudyCommand::optimize) fs::create_directories(dir + "/solutions");
  return f;
}

StudyRunSummary run_study(const StudySpec& spec, const std::vector<StudyCase>& cases, StudyFolder& folder,
                          std::vector<std::unique_ptr<CaseWorker>>& workers, const StudyRunOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  StudyRunSummary s;
  s.total = cases.size();
  s.resumed = folder.resumed;
  const std::string results = folder.dir + "/results.csv";
  std::vector<bool> started(cases.size(), false);
  std::size_t remaining = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) remaining += folder.finished[i] ? 0 : 1;
  std::vector<int> running(workers.size(), -1);
  std::size_t next_scan = 0;  // cases below it are all started or finished
  auto ready = [&](std::size_t i) {
    if (started[i] || folder.finished[i]) return false;
    const int p = cases[i].predecessor;
    return p < 0 || folder.finished[static_cast<std::size_t>(p)];
  };
  auto progress = [&](bool final_line) {
    if (!options.progress) return;
    const std::size_t done = s.resumed + s.ran;
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double eta = s.ran > 0 ? el / static_cast<double>(s.ran) * static_cast<double>(s.total - done)
                                 : std::numeric_limits<double>::quiet_NaN();
    std::fprintf(stderr, "\rstudy: %zu/%zu done%s, %zu failed, %s elapsed, ETA %s   %s", done, s.total,
                 s.resumed ? fmt::format(" ({} resumed)", s.resumed).c_str() : "", s.failed, duration_text(el).c_str(),
                 duration_text(eta).c_str(), final_line ? "\n" : "");
    std::fflush(stderr);
  };
  progress(false);
  while (remaining > 0) {
    if (options.interrupted && options.interrupted->load()) {
      s.interrupted = true;
      break;
    }
    bool moved = false;
    // Free workers take the lowest-numbered ready cases.
    for (std::size_t w = 0; w < workers.size(); ++w) {
      if (running[w] >= 0) continue;
      while (next_scan < cases.size() && (started[next_scan] || folder.finished[next_scan])) ++next_scan;
      std::size_t i = next_scan;
      while (i < cases.size() && !ready(i)) ++i;
      if (i >= cases.size()) break;
      CaseTask t{static_cast<int>(i), {}};
      const int p = cases[i].predecessor;
      if (p >= 0 && folder.succeeded[static_cast<std::size_t>(p)]) t.warm = read_text(solution_path(folder.dir, p));
      started[i] = true;
      running[w] = static_cast<int>(i);
      workers[w]->start(t);
      moved = true;
    }
    for (std::size_t w = 0; w < workers.size(); ++w) {
      if (running[w] < 0) continue;
      std::optional<CaseOutcome> o = workers[w]->poll();
      if (!o) continue;
      const std::size_t i = static_cast<std::size_t>(running[w]);
      running[w] = -1;
      moved = true;
      // A case that ends after Ctrl-C may have been stopped by it: not a result.
      if (options.interrupted && options.interrupted->load()) continue;
      // The solution first: a row on file means its neighbour can start from it.
      if (o->ok && !o->solution.empty()) write_file_atomically(solution_path(folder.dir, static_cast<int>(i)), o->solution);
      append_row(results, results_row(spec, cases[i], *o));
      folder.finished[i] = true;
      folder.succeeded[i] = o->ok;
      --remaining;
      ++s.ran;
      s.failed += o->ok ? 0 : 1;
      progress(false);
    }
    if (!moved) {
      // Sleep until a worker answers: on the pipes of busy processes and
      // threads (woken by a signal or after 50 ms, to see an interrupt);
      // with a worker that has none (an MPI rank, which holds a second case
      // queued meanwhile), at most 1 ms.
      std::vector<pollfd> fds;
      bool all_fds = true;
      for (std::size_t w = 0; w < workers.size(); ++w) {
        if (running[w] < 0) continue;
        const int fd = workers[w]->ready_fd();
        if (fd < 0) all_fds = false;
        else fds.push_back({fd, POLLIN, 0});
      }
      if (all_fds && !fds.empty()) {
        (void)::poll(fds.data(), fds.size(), 50);
      } else {
        const timespec wait{0, 1000000};
        (void)::ppoll(fds.data(), fds.size(), &wait, nullptr);
      }
    }
  }
  for (auto& w : workers) w->stop();
  progress(true);
  const std::string text = read_text(results);
  s.summary = study_summary(spec, parse_results(text, results), cases.size());
  s.summary["interrupted"] = s.interrupted;
  write_file_atomically(folder.dir + "/summary.json", s.summary.dump(2) + "\n");
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

}  // namespace ascentopt::problems
