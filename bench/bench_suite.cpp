#include "bench/bench_suite.hpp"

#include <fmt/format.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "problems/ascent/ascent_ocp.hpp"
#include "problems/benchmarks/benchmark.hpp"
#include "problems/common/config_reader.hpp"
#include "problems/launch3d/launch3d_config.hpp"
#include "problems/ascent/mission_config.hpp"

namespace ascentopt::bench {

using namespace ascentopt::problems;

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// One timed run of a case.
struct RunSample {
  double objective = 0.0, wall = 0.0, eval = 0.0;
  int iterations = 0, nodes = 0;
  bool converged = false;
};

// Runs `once` the configured number of times and folds the samples into the
// row; the check compares the median-run objective (all runs solve the same
// problem the same way, so they agree to round-off).
void repeat(BenchRow& row, const BenchOptions& opt, const std::function<RunSample()>& once,
                const std::function<bool(double)>& check) {
  const int runs = opt.quick ? 1 : std::max(1, opt.repeats);
  std::vector<double> walls;
  double wall_sum = 0.0, eval_sum = 0.0;
  bool converged = true;
  RunSample last;
  for (int k = 0; k < runs; ++k) {
    last = once();
    walls.push_back(last.wall);
    wall_sum += last.wall;
    eval_sum += last.eval;
    converged = converged && last.converged;
  }
  row.runs = runs;
  row.objective = last.objective;
  row.iterations = last.iterations;
  row.nodes = last.nodes;
  row.converged = converged;
  row.median_wall_s = median(walls);
  row.min_wall_s = *std::min_element(walls.begin(), walls.end());
  row.max_wall_s = *std::max_element(walls.begin(), walls.end());
  row.eval_share = wall_sum > 0.0 ? eval_sum / wall_sum : 0.0;
  if (std::isfinite(row.reference) && row.reference != 0.0) {
    row.relative_error = row.reference_kind == "hand-tuned" ? (row.objective - row.reference) / std::abs(row.reference)
                                                            : std::abs(row.objective - row.reference) / std::abs(row.reference);
  }
  row.correct = converged && check(row.objective);
  if (!converged && row.note.empty()) row.note = "solver did not converge";
}

// A published benchmark from its config file.
BenchCase benchmark_case(const std::string& name, const std::string& file, double tolerance) {
  return {name, [name, file, tolerance](const BenchOptions& opt) {
            const BenchmarkConfig cfg = load_benchmark_config(opt.configs_dir + "/" + file);
            BenchRow row;
            row.name = name;
            row.reference_kind = "published";
            row.reference = cfg.reference_objective.value_or(std::numeric_limits<double>::quiet_NaN());
            row.tolerance = tolerance;
            std::string objective_name;
            repeat(
                row, opt,
                [&]() {
                  const auto t0 = Clock::now();
                  const BenchmarkResult r = solve_benchmark(cfg);
                  RunSample s;
                  s.wall = seconds_since(t0);
                  s.eval = r.solver.eval_seconds;
                  s.objective = r.objective;
                  s.iterations = r.solver.iterations;
                  s.nodes = r.intervals;
                  s.converged = r.solver.success;
                  objective_name = r.objective_name;
                  return s;
                },
                [&](double obj) { return std::abs(obj - row.reference) <= tolerance; });
            row.objective_name = objective_name;
            return row;
          }};
}

// A thesis mission optimised (problems::optimize_ascent with its optimize:
// section); its check: the optimum is not below the hand-tuned flight.
BenchCase mission_case(const std::string& name, const std::string& file) {
  return {name, [name, file](const BenchOptions& opt) {
            const std::string path = opt.configs_dir + "/" + file;
            const LoadedMission loaded = load_mission(path);
            OptimizeSettings st = load_optimize_settings(path);
            if (opt.quick) {  // a coarse single mesh: correctness of the pipeline, not of the last kilogram
              st.intervals_per_phase = std::min(st.intervals_per_phase, 10);
              st.mesh_iterations = 1;
            }
            BenchRow row;
            row.name = name;
            row.objective_name = "m_f kg";
            row.reference_kind = "hand-tuned";
            try {
              repeat(
                  row, opt,
                  [&]() {
                    const auto t0 = Clock::now();
                    const OptimizeResult r = optimize_ascent(loaded.mission, st);
                    RunSample s;
                    s.wall = seconds_since(t0);
                    s.eval = r.solver.eval_seconds;
                    s.objective = r.final_mass;
                    s.iterations = r.solver.iterations;
                    for (int k : r.intervals) s.nodes += k;
                    s.converged = r.solver.success;
                    row.reference = r.hand_tuned_final_mass;
                    return s;
                  },
                  // The hand-tuned flight is a feasible point of (nearly) the
                  // same problem; 0.1 kg allows for the smooth NLP models.
                  [&](double obj) { return obj >= row.reference - 0.1; });
              if (row.converged && !row.correct) row.note = "optimum below the hand-tuned flight";
            } catch (const std::invalid_argument& e) {
              // The optimiser's own "not supported" answers (air-breathing legs, ...).
              row.supported = false;
              row.note = e.what();
            }
            return row;
          }};
}

// Betts' Delta III (configs/delta3_betts.yaml, problems::optimize_launch3d
// from its own cold start): Betts' 7529.712 kg within 0.01 kg, his digits.
BenchCase delta3_case() {
  return {"Delta III", [](const BenchOptions& opt) {
            const LoadedLaunch3d loaded = load_launch3d(opt.configs_dir + "/delta3_betts.yaml");
            BenchRow row;
            row.name = "Delta III";
            row.objective_name = "m_f kg";
            row.reference_kind = "published";
            row.reference = 7529.712;  // Betts, ex. 6.15
            row.tolerance = 0.01;
            repeat(
                row, opt,
                [&]() {
                  const auto t0 = Clock::now();
                  const Launch3dResult r = optimize_launch3d(loaded.problem, loaded.settings);
                  RunSample s;
                  s.wall = seconds_since(t0);
                  s.eval = r.eval_seconds;
                  s.objective = r.final_mass;
                  s.iterations = r.total_iterations;
                  for (int k : r.intervals) s.nodes += k;
                  s.converged = r.success;
                  return s;
                },
                [&](double obj) { return std::abs(obj - row.reference) <= row.tolerance; });
            return row;
          }};
}

nlohmann::json row_json(const BenchRow& r) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return {{"case", r.name},
          {"objective_name", r.objective_name},
          {"reference_kind", r.reference_kind},
          {"supported", r.supported},
          {"converged", r.converged},
          {"correct", r.correct},
          {"objective", num(r.objective)},
          {"reference", num(r.reference)},
          {"relative_error", num(r.relative_error)},
          {"tolerance", r.tolerance},
          {"iterations", r.iterations},
          {"nodes", r.nodes},
          {"runs", r.runs},
          {"median_wall_s", r.median_wall_s},
          {"min_wall_s", r.min_wall_s},
          {"max_wall_s", r.max_wall_s},
          {"eval_share", r.eval_share},
          {"peak_rss_kb", r.peak_rss_kb},
          {"cpu_s", r.cpu_s},
          {"note", r.note}};
}

BenchRow row_from_json(const nlohmann::json& j) {
  auto num = [&](const char* k) {
    return j.contains(k) && j[k].is_number() ? j[k].get<double>() : std::numeric_limits<double>::quiet_NaN();
  };
  BenchRow r;
  r.name = j.value("case", "");
  r.objective_name = j.value("objective_name", "");
  r.reference_kind = j.value("reference_kind", "");
  r.supported = j.value("supported", true);
  r.converged = j.value("converged", false);
  r.correct = j.value("correct", false);
  r.objective = num("objective");
  r.reference = num("reference");
  r.relative_error = num("relative_error");
  r.tolerance = j.value("tolerance", 0.0);
  r.iterations = j.value("iterations", 0);
  r.nodes = j.value("nodes", 0);
  r.runs = j.value("runs", 0);
  r.median_wall_s = j.value("median_wall_s", 0.0);
  r.min_wall_s = j.value("min_wall_s", 0.0);
  r.max_wall_s = j.value("max_wall_s", 0.0);
  r.eval_share = j.value("eval_share", 0.0);
  r.note = j.value("note", "");
  return r;
}

}  // namespace

std::vector<BenchCase> bench_cases() {
  std::vector<BenchCase> cases{delta3_case()};
  // Every registered benchmark, with the tolerance its model file states.
  for (const BenchmarkDefinition* d : benchmark_registry())
    cases.push_back(benchmark_case(d->title, d->config_file, d->bench_tolerance));
  for (const char* mission : {"delta2", "apollo11", "rabcc"})
    cases.push_back(mission_case(mission, std::string(mission) + ".yaml"));
  return cases;
}

nlohmann::json run_isolated(const std::function<nlohmann::json()>& fn, ChildUsage& usage) {
  usage = ChildUsage{};
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error(std::string("bench: pipe: ") + std::strerror(errno));
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) {
    close(fds[0]);
    close(fds[1]);
    throw std::runtime_error(std::string("bench: fork: ") + std::strerror(errno));
  }
  if (pid == 0) {  // child: run, answer through the pipe, leave without unwinding the parent's state
    close(fds[0]);
    std::string text;
    try {
      text = fn().dump();
    } catch (const ConfigError& e) {
      text = nlohmann::json{{"error", e.what()}, {"bad_input", true}}.dump();
    } catch (const std::exception& e) {
      text = nlohmann::json{{"error", e.what()}}.dump();
    }
    const char* p = text.data();
    std::size_t left = text.size();
    while (left > 0) {
      const ssize_t n = write(fds[1], p, left);
      if (n <= 0) break;
      p += n;
      left -= static_cast<std::size_t>(n);
    }
    close(fds[1]);
    _exit(0);
  }
  close(fds[1]);
  std::string text;
  char buf[4096];
  for (;;) {
    const ssize_t n = read(fds[0], buf, sizeof buf);
    if (n > 0) {
      text.append(buf, static_cast<std::size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  close(fds[0]);
  int status = 0;
  struct rusage ru {};
  while (wait4(pid, &status, 0, &ru) < 0 && errno == EINTR) {
  }
  usage.peak_rss_kb = ru.ru_maxrss;  // kB on Linux
  usage.cpu_s = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  if (WIFSIGNALED(status)) return {{"error", fmt::format("crashed (signal {})", WTERMSIG(status))}};
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
    // A sanitizer or an abort handler may end the child with a status instead of the signal.
    if (WIFEXITED(status) && WEXITSTATUS(status) != 0)
      return {{"error", fmt::format("crashed (exit status {})", WEXITSTATUS(status))}};
    return {{"error", "no answer from the case's process"}};
  }
}

BenchReport run_bench_suite(const BenchOptions& options) {
  BenchReport report;
  for (const BenchCase& c : bench_cases()) {
    if (!options.only.empty() && std::find(options.only.begin(), options.only.end(), c.name) == options.only.end())
      continue;
    ChildUsage use;
    const nlohmann::json j = run_isolated([&]() { return row_json(c.run(options)); }, use);
    BenchRow row;
    if (j.contains("error")) {
      if (j.value("bad_input", false)) throw std::runtime_error("bench: case '" + c.name + "': " + j["error"].get<std::string>());
      row.name = c.name;
      row.note = j["error"].get<std::string>();
    } else {
      row = row_from_json(j);
    }
    row.peak_rss_kb = use.peak_rss_kb;
    row.cpu_s = row.runs > 0 ? use.cpu_s / row.runs : use.cpu_s;
    if (row.supported && !row.correct) report.ok = false;
    report.rows.push_back(std::move(row));
  }
  return report;
}

namespace {

// A table's columns: the title, the width in the text table (negative:
// left-aligned) and the Markdown alignment rule.
struct TableColumn {
  const char* title;
  int width;
};

// One table, two renderings: fixed-width text for the console, Markdown
// for docs/bench.md.
std::string render_table(const std::vector<TableColumn>& columns, const std::vector<std::vector<std::string>>& rows,
                         bool markdown) {
  std::string out;
  const auto line = [&](const std::vector<std::string>& cells) {
    for (std::size_t i = 0; i < columns.size(); ++i) {
      const int w = columns[i].width;
      if (markdown) out += "| " + cells[i] + " ";
      else out += (i == 0 ? "" : i + 1 == columns.size() ? "  " : " ") +
                  (w < 0 ? fmt::format("{:<{}}", cells[i], -w) : fmt::format("{:>{}}", cells[i], w));
    }
    out += markdown ? "|\n" : "\n";
  };
  std::vector<std::string> titles;
  for (const auto& c : columns) titles.emplace_back(c.title);
  line(titles);
  if (markdown) {
    for (const auto& c : columns) out += c.width < 0 ? "|---" : "|---:";
    out += "|\n";
  }
  for (const auto& r : rows) line(r);
  return out;
}

const std::vector<TableColumn> kBenchColumns{{"case", -14},  {"objective", 14}, {"reference", 14}, {"rel.err", 10},
                                             {"iters", 6},   {"interv", 6},     {"median s", 9},   {"cpu s", 8},
                                             {"eval%", 6},   {"peak MB", 8},    {"check", -1}};

std::vector<std::vector<std::string>> bench_cells(const BenchReport& report, bool markdown) {
  std::vector<std::vector<std::string>> rows;
  for (const BenchRow& r : report.rows) {
    auto f = [](double v, int prec) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, prec) : std::string("-"); };
    const int prec = std::abs(r.reference) > 100.0 ? 3 : 7;
    std::string rel = std::isfinite(r.relative_error) ? fmt::format("{:+.2e}", r.relative_error) : "-";
    if (r.reference_kind == "hand-tuned" && std::isfinite(r.relative_error))
      rel = fmt::format("{:+.2f}", 100 * r.relative_error) + (markdown ? " %" : "%");
    const std::string check = !r.supported ? "unsupported" : r.correct ? "ok" : "FAIL";
    rows.push_back({r.name, f(r.objective, prec), f(r.reference, prec), rel, std::to_string(r.iterations),
                    std::to_string(r.nodes), fmt::format("{:.4f}", r.median_wall_s), fmt::format("{:.4f}", r.cpu_s),
                    fmt::format("{:.1f}", 100.0 * r.eval_share), fmt::format("{:.1f}", r.peak_rss_kb / 1024.0),
                    check + (r.note.empty() ? "" : " (" + r.note + ")")});
  }
  return rows;
}

}  // namespace

std::string bench_table(const BenchReport& report) {
  return render_table(kBenchColumns, bench_cells(report, false), false) +
         "reference: published optimum (rel.err = |objective - reference| / reference), or the hand-tuned flight of the\n"
         "same mission (rel.err = the optimum's gain over it); median s: median wall time of the runs; cpu s: CPU time\n"
         "per run (user + system, not inflated by other load on the cores); eval% = time in function evaluations / wall\n"
         "time; peak MB = ru_maxrss of the case's own process.\n";
}

std::string bench_markdown(const BenchReport& report) { return render_table(kBenchColumns, bench_cells(report, true), true); }

nlohmann::json bench_json(const BenchReport& report) {
  nlohmann::json rows = nlohmann::json::array();
  for (const BenchRow& r : report.rows) rows.push_back(row_json(r));
  return {{"ok", report.ok}, {"cases", rows}};
}

ScalingReport run_delta3_scaling(const BenchOptions& options, const std::vector<int>& intervals_per_phase) {
  ScalingReport report;
  const LoadedLaunch3d loaded = load_launch3d(options.configs_dir + "/delta3_betts.yaml");
  const int runs = options.quick ? 1 : std::max(1, std::min(options.repeats, 3));
  for (int n : intervals_per_phase) {
    ChildUsage use;
    const nlohmann::json j = run_isolated(
        [&]() {
          Launch3dSettings st = loaded.settings;
          st.intervals.clear();
          st.intervals_per_phase = n;
          st.max_intervals = std::max(st.max_intervals, n);
          st.mesh_iterations = 1;  // one solve on this mesh: the size is what varies
          std::vector<double> walls;
          Launch3dResult r;
          for (int k = 0; k < runs; ++k) {
            const auto t0 = Clock::now();
            r = optimize_launch3d(loaded.problem, st);
            walls.push_back(seconds_since(t0));
          }
          return nlohmann::json{{"converged", r.success},   {"objective", r.final_mass}, {"iterations", r.total_iterations},
                                {"nodes", r.nodes},         {"variables", r.variables},  {"constraints", r.constraints},
                                {"wall_s", median(walls)},  {"eval_s", r.eval_seconds},  {"solver_s", r.solver.wall_seconds},
                                {"status", r.solver.status}};
        },
        use);
    ScalingRow row;
    row.intervals_per_phase = n;
    row.peak_rss_kb = use.peak_rss_kb;
    row.cpu_s = use.cpu_s / runs;
    if (j.contains("error")) {
      row.status = j["error"].get<std::string>();
    } else {
      row.converged = j["converged"].get<bool>();
      row.objective = j["objective"].get<double>();
      row.iterations = j["iterations"].get<int>();
      row.nodes = j["nodes"].get<int>();
      row.variables = j["variables"].get<int>();
      row.constraints = j["constraints"].get<int>();
      row.wall_s = j["wall_s"].get<double>();
      row.eval_s = j["eval_s"].get<double>();
      row.status = j["status"].get<std::string>();
      row.per_iteration_s = row.iterations > 0 ? row.wall_s / row.iterations : 0.0;
    }
    report.rows.push_back(row);
  }
  // Least-squares slope of log(time) against log(variables), converged rows.
  auto slope = [&](auto value) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int n = 0;
    for (const ScalingRow& r : report.rows) {
      const double y = value(r);
      if (!r.converged || r.variables <= 0 || !(y > 0.0)) continue;
      const double lx = std::log(static_cast<double>(r.variables)), ly = std::log(y);
      sx += lx;
      sy += ly;
      sxx += lx * lx;
      sxy += lx * ly;
      ++n;
    }
    if (n < 2) return std::numeric_limits<double>::quiet_NaN();
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
  };
  report.exponent_per_iteration = slope([](const ScalingRow& r) { return r.per_iteration_s; });
  report.exponent_total = slope([](const ScalingRow& r) { return r.wall_s; });
  return report;
}

namespace {

const std::vector<TableColumn> kScalingColumns{{"int/phase", 9}, {"nodes", 6},    {"variables", 9}, {"constr.", 9},
                                               {"iters", 6},     {"m_f kg", 12},  {"total s", 10},  {"cpu s", 9},
                                               {"s/iteration", 12}, {"eval%", 6}, {"peak MB", 8},   {"status", -1}};

std::vector<std::vector<std::string>> scaling_cells(const ScalingReport& report) {
  std::vector<std::vector<std::string>> rows;
  for (const ScalingRow& r : report.rows)
    rows.push_back({std::to_string(r.intervals_per_phase), std::to_string(r.nodes), std::to_string(r.variables),
                    std::to_string(r.constraints), std::to_string(r.iterations), fmt::format("{:.4f}", r.objective),
                    fmt::format("{:.4f}", r.wall_s), fmt::format("{:.4f}", r.cpu_s), fmt::format("{:.6f}", r.per_iteration_s),
                    fmt::format("{:.1f}", r.wall_s > 0 ? 100.0 * r.eval_s / r.wall_s : 0.0),
                    fmt::format("{:.1f}", r.peak_rss_kb / 1024.0), r.status});
  return rows;
}

std::string scaling_fit(const ScalingReport& report) {
  return fmt::format("log-log fit against the number of variables: time per iteration ~ n^{:.2f}, total time ~ n^{:.2f}\n",
                     report.exponent_per_iteration, report.exponent_total);
}

}  // namespace

std::string scaling_table(const ScalingReport& report) {
  return render_table(kScalingColumns, scaling_cells(report), false) + scaling_fit(report);
}

std::string scaling_markdown(const ScalingReport& report) {
  return render_table(kScalingColumns, scaling_cells(report), true) + "\n" + scaling_fit(report);
}

nlohmann::json scaling_json(const ScalingReport& report) {
  nlohmann::json rows = nlohmann::json::array();
  for (const ScalingRow& r : report.rows)
    rows.push_back({{"intervals_per_phase", r.intervals_per_phase}, {"nodes", r.nodes}, {"variables", r.variables},
                    {"constraints", r.constraints}, {"iterations", r.iterations}, {"converged", r.converged},
                    {"objective", r.objective}, {"wall_s", r.wall_s}, {"eval_s", r.eval_s},
                    {"per_iteration_s", r.per_iteration_s}, {"peak_rss_kb", r.peak_rss_kb}, {"cpu_s", r.cpu_s},
                    {"status", r.status}});
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return {{"rows", rows},
          {"exponent_per_iteration", num(report.exponent_per_iteration)},
          {"exponent_total", num(report.exponent_total)}};
}

}  // namespace ascentopt::bench
