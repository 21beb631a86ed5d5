#include "app/study_command.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <thread>

#include "app/study_mpi.hpp"
#include "optim/ipopt_solver.hpp"
#include "problems/study/study_plots.hpp"
#include "problems/study/study_runner.hpp"

namespace ascentopt::app {

namespace {

std::atomic<bool> study_interrupted{false};
void on_study_interrupt(int) {
  study_interrupted.store(true);
  optim::request_solver_stop();  // a case solving in this process stops at its next iteration (and is not recorded)
}

}  // namespace

StudyCommand::StudyCommand(CLI::App& app) {
  subcommand = app.add_subcommand("study", "Trade study: a sweep or a Monte Carlo sample of a mission, in parallel, resumable");
  subcommand->add_option("study", config, "Study YAML file (kind: study; docs/study.md)")->required();
  subcommand->add_option("--out", out_dir, "Folder for results.csv, summary.json and the plots; an unfinished one resumes")
      ->required();
  subcommand->add_option("--jobs", jobs, "Cases run at once, in processes (default: the number of cores)")
      ->check(CLI::Range(1, 1024));
  subcommand->add_flag("!--no-plots", plots, "Skip the gnuplot figures");
}

void print_study_outcome(const problems::StudySpec& spec, const problems::StudyRunSummary& s, const std::string& dir) {
  fmt::print("study: {} cases of {} ({}, {}): {} ran now, {} resumed, {} failed in all, {:.2f} s\n", s.total,
             spec.mission_file, problems::to_string(spec.command), spec.monte_carlo ? "Monte Carlo" : "sweep", s.ran,
             s.resumed, s.summary.value("failed", 0), s.seconds);
  const auto& outs = s.summary["outputs"];
  for (const std::string& name : spec.plot_outputs) {
    if (!outs.contains(name) || outs[name].value("count", 0) == 0) continue;
    const auto& o = outs[name];
    fmt::print("  {:<24} mean {:.6g}, sd {:.4g}, p1 {:.6g}, p50 {:.6g}, p99 {:.6g} ({} cases)\n", name,
               o["mean"].get<double>(), o["std"].get<double>(), o["p1"].get<double>(), o["p50"].get<double>(),
               o["p99"].get<double>(), o["count"].get<int>());
  }
  for (const auto& [reason, count] : s.summary["failure_reasons"].items())
    fmt::print("  failed: {} x {}\n", count.get<int>(), reason);
  if (s.interrupted)
    fmt::print("interrupted: {} of {} cases are in {}/results.csv; run the same command again to resume\n",
               s.resumed + s.ran, s.total, dir);
  fmt::print("wrote {0}/results.csv and {0}/summary.json\n", dir);
}

int StudyCommand::run() const {
  if (mpi_world_size() > 1) return run_study_on_ranks(*this);
  const problems::StudySpec spec = problems::read_study(config);
  const std::vector<problems::StudyCase> cases = problems::study_cases(spec);
  prepare_output_dir(out_dir);
  problems::StudyFolder folder = [&] {
    try {
      return problems::open_study_folder(spec, cases, out_dir);
    } catch (const problems::StudyFolderError& e) {
      throw UsageError(std::string("--out: ") + e.what());
    }
  }();
  std::size_t left = 0;
  for (bool f : folder.finished) left += f ? 0 : 1;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int n = static_cast<int>(std::min<std::size_t>(jobs > 0 ? jobs : cores, std::max<std::size_t>(left, 1)));
  std::vector<std::unique_ptr<problems::CaseWorker>> workers;
  if (n == 1) workers.push_back(problems::inline_worker(spec, cases));
  else workers = problems::process_workers(spec, cases, n);
  std::signal(SIGINT, on_study_interrupt);
  std::signal(SIGTERM, on_study_interrupt);
  problems::StudyRunOptions options;
  options.out_dir = out_dir;
  options.progress = isatty(fileno(stderr)) != 0;
  options.interrupted = &study_interrupted;
  const problems::StudyRunSummary s = problems::run_study(spec, cases, folder, workers, options);
  print_study_outcome(spec, s, out_dir);
  if (plots && !s.interrupted)
    for (const std::string& png : problems::plot_study(out_dir, problems::plot_request(spec))) fmt::print("plot: {}\n", png);
  return s.interrupted ? 130 : 0;
}

}  // namespace ascentopt::app
