// `ascentopt tune CONFIG [--out DIR]`: reads the mission and its `tune:`
// section, runs the NLopt search with a progress line, prints the outcome
// and writes DIR/tuned.yaml (the input with the tuned values, comments kept),
// DIR/summary.json (the tuned flight's summary plus `tuned`, `evaluations`,
// `final_mass_kg`) and DIR/tune_history.csv.
#include "app/tune_command.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "app/file_kinds.hpp"
#include "problems/common/outputs.hpp"

namespace ascentopt::app {

namespace {

std::string point_text(const problems::TuneSettings& s, const std::vector<double>& x) {
  std::string out;
  for (std::size_t i = 0; i < x.size() && i < s.parameters.size(); ++i)
    out += fmt::format("{}{} = {:.6g}", i ? ", " : "", s.parameters[i].key_path, x[i]);
  return out;
}

}  // namespace

TuneCommand::TuneCommand(CLI::App& app) {
  subcommand = app.add_subcommand("tune", "Tune the `tune:` parameters of a mission with NLopt (hand-tuned guidance)");
  subcommand->add_option("config", config, "Mission YAML file with a tune: section")->required();
  subcommand->add_option("--out", out_dir, "Directory for tuned.yaml, summary.json and tune_history.csv");
}

problems::TuneProgress tune_progress_printer(const problems::TuneSettings& settings) {
  const bool tty = isatty(fileno(stderr)) != 0;
  return [tty, settings, last_best = -1](const problems::TuneEvaluation& e, const problems::TuneEvaluation& best) mutable {
    const std::string line =
        fmt::format("eval {:>4}/{}  {:>8.2f} s  this {:>12.3f} kg{}  best {:>12.3f} kg at {}", e.index,
                    settings.max_evaluations, e.seconds, e.objective, e.feasible ? "" : " (failed)", best.objective,
                    point_text(settings, best.x));
    if (tty) {
      fmt::print(stderr, "\r{:<160.160}", line);
      std::fflush(stderr);
    } else if (best.index != last_best || e.index % 25 == 0) {
      fmt::print(stderr, "{}\n", line);
    }
    last_best = best.index;
  };
}

void print_tune_result(const problems::TuneResult& r) {
  if (isatty(fileno(stderr))) fmt::print(stderr, "\n");
  const problems::TuneSettings& s = r.settings;
  fmt::print("tune: {} ({}), {} evaluations in {:.2f} s\n", problems::to_string(s.algorithm), r.status, r.history.size(),
             r.seconds);
  for (std::size_t i = 0; i < s.parameters.size(); ++i) {
    const auto& p = s.parameters[i];
    fmt::print("  {:<44} {:>14.6f} -> {:>14.6f}   [{}, {}]\n", p.key_path, p.initial, r.best.x[i], p.lo, p.hi);
  }
  std::size_t failed = 0;
  for (const auto& e : r.history) failed += e.feasible ? 0 : 1;
  const auto mass = [](const problems::TuneEvaluation& e) {
    return e.feasible ? fmt::format("{:.2f} kg", e.final_mass) : "failed (" + e.reason + ")";
  };
  fmt::print("final mass in orbit: hand-tuned {}, tuned {}", mass(r.initial), mass(r.best));
  if (r.initial.feasible && r.best.feasible) fmt::print(" ({:+.2f} kg)", r.best.final_mass - r.initial.final_mass);
  fmt::print("\n{} of {} trials failed (reasons in the history)\n", failed, r.history.size());
}

void write_tune_outputs(const std::string& dir, const problems::TuneResult& r) {
  std::filesystem::create_directories(dir);
  problems::write_file_atomically(dir + "/tuned.yaml", r.tuned_text);
  problems::write_file_atomically(dir + "/tune_history.csv", problems::tune_history_csv(r));
  nlohmann::json j = problems::summary_json(r.tuned_mission, r.tuned);
  nlohmann::json tuned = nlohmann::json::object(), params = nlohmann::json::array();
  for (std::size_t i = 0; i < r.settings.parameters.size(); ++i) {
    const auto& p = r.settings.parameters[i];
    tuned[p.key_path] = r.best.x[i];
    params.push_back({{"key", p.key_path}, {"lo", p.lo}, {"hi", p.hi}, {"initial", p.initial}, {"tuned", r.best.x[i]}});
  }
  j["tuned"] = tuned;
  j["parameters"] = params;
  j["evaluations"] = r.history.size();
  j["final_mass_kg"] = r.best.feasible ? nlohmann::json(r.best.final_mass) : nlohmann::json(nullptr);
  j["hand_tuned_final_mass_kg"] = r.initial.feasible ? nlohmann::json(r.initial.final_mass) : nlohmann::json(nullptr);
  j["objective_kg"] = r.best.objective;
  j["algorithm"] = problems::to_string(r.settings.algorithm);
  j["status"] = r.status;
  j["seed"] = r.settings.seed;
  j["objective"] = r.settings.inner_optimal ? "optimal" : "simulation";
  j["tune_seconds"] = r.seconds;
  problems::write_file_atomically(dir + "/summary.json", j.dump(2) + "\n");
  fmt::print("wrote {0}/tuned.yaml, {0}/summary.json and {0}/tune_history.csv\n", dir);
}

core::Mission tune_for_optimize(const problems::TuneInput& input) {
  const problems::TuneResult r = problems::tune_mission(input, tune_progress_printer(input.settings));
  print_tune_result(r);
  return r.tuned_mission;
}

int TuneCommand::run() const {
  prepare_output_dir(out_dir);
  problems::ConfigReader file(config);
  require_kind(file, "tune", {"launch"});
  const problems::TuneInput input = problems::read_tune_input(file);
  const problems::TuneResult r = problems::tune_mission(input, tune_progress_printer(input.settings));
  print_tune_result(r);
  if (!out_dir.empty()) write_tune_outputs(out_dir, r);
  return r.best.feasible ? 0 : 1;
}

}  // namespace ascentopt::app
