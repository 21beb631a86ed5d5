#include "problems/common/html_report.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "problems/common/outputs.hpp"
#include "problems/common/report.hpp"
#include "problems/study/study_plots.hpp"

namespace ascentopt::problems {

namespace fs = std::filesystem;
using nlohmann::json;

std::string html_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string base64(const std::string& bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 | static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += {kAlphabet[v >> 18], kAlphabet[(v >> 12) & 63], kAlphabet[(v >> 6) & 63], kAlphabet[v & 63]};
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    out += {kAlphabet[v >> 18], kAlphabet[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 | static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += {kAlphabet[v >> 18], kAlphabet[(v >> 12) & 63], kAlphabet[(v >> 6) & 63], '='};
  }
  return out;
}

std::optional<ThesisReference> thesis_reference(const std::string& mission_name) {
  const auto cites = [&](const char* table) { return mission_name.find(table) != std::string::npos; };
  if (cites("thesis Table 5.1"))
    return ThesisReference{"Apollo 11 (Saturn V)",
                           {},
                           {{"S-IC", "thesis Table 5.4 (eq 81 on the flight events of Table 5.2)", 5.463e12},
                            {"S-II", "thesis Table 5.4", 2.396e12},
                            {"S-IVB", "thesis Table 5.4", 5.704e11}}};
  if (cites("thesis Table 5.6"))
    return ThesisReference{"Delta II",
                           {{"structural fraction", "thesis section 5.2.3, Fig 5.16", 0.082},
                            {"propellant fraction", "thesis section 5.2.3, Fig 5.16 (\"nearly 91 %\")", 0.91}},
                           {}};
  if (cites("thesis Table 5.7"))
    return ThesisReference{"RABCC",
                           {{"structural fraction", "thesis section 5.2.3, Fig 5.17", 0.40},
                            {"propellant fraction", "thesis section 5.2.3, Fig 5.17 (\"nearly 60 %\")", 0.60}},
                           {}};
  return std::nullopt;
}

namespace {

// The folder's main file and what it holds, read once.
struct RunFolder {
  RunFolderKind kind;
  std::string file;
  json data;
};

RunFolder read_run_folder(const std::string& run_dir) {
  if (!fs::is_directory(run_dir)) throw ReportInputError(run_dir + ": not a folder");
  if (fs::exists(run_dir + "/study.json") && fs::exists(run_dir + "/results.csv")) {
    if (!fs::exists(run_dir + "/summary.json"))
      throw ReportInputError(run_dir + ": a study folder without summary.json (written when the study ends or is interrupted)");
    return {RunFolderKind::study, run_dir + "/summary.json", read_json_file(run_dir + "/summary.json")};
  }
  if (fs::exists(run_dir + "/comparison.json"))
    return {RunFolderKind::comparison, run_dir + "/comparison.json", read_json_file(run_dir + "/comparison.json")};
  if (!fs::exists(run_dir + "/summary.json"))
    throw ReportInputError(run_dir + ": no summary.json or comparison.json: not the output folder (--out) of "
                           "simulate, optimize, tune, compare or study");
  json summary = read_json_file(run_dir + "/summary.json");
  const bool flight = summary.contains("events") && summary.contains("energy") && summary.contains("lambda_velocity_change");
  return {flight ? RunFolderKind::flight : RunFolderKind::optimum, run_dir + "/summary.json", std::move(summary)};
}

}  // namespace

RunFolderKind run_folder_kind(const std::string& run_dir) { return read_run_folder(run_dir).kind; }

namespace {

// A folder of its own under the system's temporary folder, removed with the
// object: gnuplot works there, so the run folder is only read.
class ScratchFolder {
 public:
  ScratchFolder() {
    std::string pattern = (fs::temp_directory_path() / "ascentopt-report-XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("cannot make a temporary folder for the report's plots");
    path_ = pattern;
  }
  ~ScratchFolder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

double number(const json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : std::nan("");
}

std::string num(double v, const char* format = "{:.6g}") {
  return std::isfinite(v) ? fmt::format(fmt::runtime(format), v) : std::string("—");
}

std::string scalar_text(const json& v) {
  if (v.is_null()) return "—";
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (v.is_number()) return num(v.get<double>(), "{:.10g}");
  if (v.is_string()) return v.get<std::string>();
  if (v.is_array()) {
    std::string s;
    for (const auto& e : v) s += (s.empty() ? "" : ", ") + scalar_text(e);
    return s;
  }
  return v.dump();
}

// Nested keys joined with '.'; arrays of objects are left to their own tables.
void flatten(const json& j, const std::string& prefix, std::vector<std::vector<std::string>>& rows) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it->is_object()) flatten(*it, key, rows);
    else if (it->is_array() && !it->empty() && it->front().is_object()) continue;
    else rows.push_back({key, scalar_text(*it)});
  }
}

class Page {
 public:
  void heading(const std::string& text) { body_ += "<h2>" + html_escape(text) + "</h2>\n"; }
  void paragraph(const std::string& text) { body_ += "<p>" + html_escape(text) + "</p>\n"; }
  void note(const std::string& text) { body_ += "<p class=\"note\">" + html_escape(text) + "</p>\n"; }
  // A table; the first column is a row header.
  void table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows,
             const std::string& id = "") {
    body_ += id.empty() ? "<table>\n" : "<table id=\"" + id + "\">\n";
    body_ += "<thead><tr>";
    for (const auto& h : header) body_ += "<th>" + html_escape(h) + "</th>";
    body_ += "</tr></thead>\n<tbody>\n";
    for (const auto& r : rows) {
      body_ += "<tr>";
      for (std::size_t i = 0; i < r.size(); ++i)
        body_ += (i == 0 ? "<th scope=\"row\">" : "<td>") + html_escape(r[i]) + (i == 0 ? "</th>" : "</td>");
      body_ += "</tr>\n";
    }
    body_ += "</tbody></table>\n";
  }
  void raw(const std::string& html) { body_ += html; }

  std::string html(const std::string& title, const std::string& subtitle, const std::string& footer) const {
    return fmt::format(R"(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{0}</title>
<style>
body {{ font-family: Helvetica, Arial, sans-serif; margin: 2em auto; max-width: 1400px; padding: 0 1em; color: #222; }}
h1 {{ margin-bottom: 0.2em; }}
.subtitle {{ color: #555; margin-top: 0; }}
h2 {{ border-bottom: 1px solid #ccc; padding-bottom: 0.2em; margin-top: 1.6em; }}
table {{ border-collapse: collapse; margin: 0.6em 0; font-size: 0.95em; }}
th, td {{ border: 1px solid #ddd; padding: 0.25em 0.7em; text-align: right; }}
thead th {{ background: #f0f0f0; text-align: center; }}
tbody th {{ text-align: left; font-weight: normal; background: #fafafa; }}
.note {{ color: #555; font-size: 0.9em; }}
.figures {{ display: grid; grid-template-columns: repeat(auto-fill, minmax(560px, 1fr)); gap: 1em; }}
figure {{ margin: 0; border: 1px solid #eee; padding: 0.5em; }}
figure img {{ width: 100%; height: auto; display: block; }}
figcaption {{ font-size: 0.9em; color: #444; margin-top: 0.3em; }}
footer {{ margin-top: 2em; color: #777; font-size: 0.85em; }}
</style>
</head>
<body>
<h1>{0}</h1>
<p class="subtitle">{1}</p>
{2}<footer>{3}</footer>
</body>
</html>
)",
                       html_escape(title), html_escape(subtitle), body_, html_escape(footer));
  }

 private:
  std::string body_;
};

// Renders PLOTS as SVG from copies of DATA_FILES (names in RUN_DIR) in a
// scratch folder and adds them to the page as data URIs.
void add_figures(Page& page, HtmlReport& report, const std::string& run_dir, const std::vector<std::string>& data_files,
                 const std::vector<Plot>& plots) {
  page.heading("Figures");
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    page.note("gnuplot is not installed: no figures (the tables above are complete).");
    return;
  }
  const ScratchFolder scratch;
  for (const auto& f : data_files) fs::copy_file(run_dir + "/" + f, scratch.path() + "/" + f);
  std::string html = "<div class=\"figures\">\n";
  int failed = 0;
  for (const Plot& p : plots) {
    const std::vector<std::string> made = render_plots(scratch.path(), p.name + ".gp", {p}, PlotFormat::svg);
    if (made.empty()) {
      ++failed;
      continue;
    }
    html += fmt::format("<figure><img alt=\"{0}\" src=\"data:image/svg+xml;base64,{1}\"><figcaption>{0}</figcaption></figure>\n",
                        html_escape(p.caption), base64(read_bytes(made.front())));
    ++report.figures;
  }
  page.raw(html + "</div>\n");
  if (failed > 0) page.note(fmt::format("gnuplot could not draw {} of the {} figures.", failed, plots.size()));
  report.plotted = failed == 0;
}

std::vector<std::vector<std::string>> lambda_rows(const std::vector<const json*>& columns) {
  struct Row {
    const char* label;
    const char* key;
  };
  static constexpr Row kRows[] = {{"λ_P,KE: propellant for the kinetic energy", "P_KE"},
                                  {"λ_P,PE: propellant for the potential energy", "P_PE"},
                                  {"λ_P,LOSS: propellant lost to irreversibilities", "P_LOSS"},
                                  {"λ_P: propellant burned (the three above)", "P"},
                                  {"λ_UP: unused propellant", "UP"},
                                  {"λ_D: structure (dry mass)", "D"},
                                  {"λ_PL: payload", "PL"}};
  std::vector<std::vector<std::string>> rows;
  for (const Row& r : kRows) {
    std::vector<std::string> row{r.label};
    for (const json* c : columns) row.push_back(num(number(*c, r.key), "{:.5f}"));
    rows.push_back(row);
  }
  std::vector<std::string> sum{"λ_P + λ_UP + λ_D + λ_PL (eq 31: 1)"};
  for (const json* c : columns)
    sum.push_back(num(number(*c, "P") + number(*c, "UP") + number(*c, "D") + number(*c, "PL"), "{:.6f}"));
  rows.push_back(sum);
  return rows;
}

std::string kg(double v) { return num(v, "{:.2f}") + (std::isfinite(v) ? " kg" : ""); }

void flight_page(const std::string& run_dir, const json& s, Page& page, HtmlReport& report, std::string& subtitle) {
  const bool optimum = s.contains("solver");
  const bool tuned = !optimum && s.contains("tuned") && s["tuned"].is_object();
  subtitle = optimum ? "optimize: the Ipopt optimum, its controls re-flown open loop with the exact models"
             : tuned ? "tune: the hand-tuned guidance with its constants searched by NLopt"
                     : "simulate: the hand-tuned guidance of the mission file";
  const bool reached = s.value("status", "") == "orbit";
  const json& orbit = s.at("orbit");
  const json& burnout = s.at("burnout");

  page.heading("Summary");
  std::vector<std::vector<std::string>> rows;
  rows.push_back({"orbit reached",
                  reached ? fmt::format("yes ({:.1f} km circular)", number(orbit, "target_altitude_m") / 1000)
                          : "no: " + (s.contains("failure") && s["failure"].is_object()
                                          ? s["failure"].value("message", std::string("failed"))
                                          : std::string("failed"))});
  rows.push_back({"mass in orbit", kg(number(s, "final_mass_kg"))});
  if (optimum && s.contains("optimal") && !s.value("optimal", true))
    rows.push_back({"optimum", "none: Ipopt did not converge; the figures are its last iterate's"});
  if ((optimum || tuned) && s.contains("hand_tuned_final_mass_kg"))
    rows.push_back({"hand-tuned mass in orbit (the same file)",
                    kg(number(s, "hand_tuned_final_mass_kg")) +
                        fmt::format(" ({} {:+.2f} kg)", optimum ? "optimum" : "tuned",
                                    number(s, "final_mass_kg") - number(s, "hand_tuned_final_mass_kg"))});
  if (s.contains("below_hand_tuned") && s["below_hand_tuned"].is_boolean() && s["below_hand_tuned"].get<bool>())
    rows.push_back({"optimum", "none: Ipopt ended below the hand-tuned flight of the same file"});
  if (s.contains("kept_stages") && s["kept_stages"].is_array() && !s["kept_stages"].empty()) {
    std::string names;
    for (const json& n : s["kept_stages"])
      if (n.is_string()) names += (names.empty() ? "" : ", ") + n.get<std::string>();
    rows.push_back({"kept into orbit (the plan drops them after the last burn)", names});
  }
  if (s.contains("payload_capability_kg") && s["payload_capability_kg"].is_number())
    rows.push_back({"payload capability (margin over the payload)",
                    kg(number(s, "payload_capability_kg")) +
                        (s.contains("payload_capability_margin_kg") && s["payload_capability_margin_kg"].is_number()
                             ? fmt::format(" ({:+.2f} kg)", number(s, "payload_capability_margin_kg"))
                             : std::string())});
  if (s.contains("design") && s["design"].is_array())
    for (const json& d : s["design"])
      if (d.is_object() && d.contains("stage") && d["stage"].is_string())
        rows.push_back({"design: " + d["stage"].get<std::string>() + " propellant / inert",
                        kg(number(d, "propellant_kg")) + " / " + kg(number(d, "inert_kg")) + " (configured " +
                            kg(number(d, "configured_propellant_kg")) + " / " + kg(number(d, "configured_inert_kg")) + ")"});
  rows.push_back({"payload (configured)", kg(number(s, s.contains("configured_payload_kg") ? "configured_payload_kg" : "payload_mass_kg"))});
  if (s.contains("configured_payload_kg") && number(s, "configured_payload_kg") != number(s, "payload_mass_kg"))
    rows.push_back({"payload (the optimum's)", kg(number(s, "payload_mass_kg"))});
  rows.push_back({"payload margin (propellant left in orbit)", kg(number(s, "payload_margin_kg"))});
  rows.push_back({"deliverable payload (payload + margin)", kg(number(s, "deliverable_payload_kg"))});
  rows.push_back({"liftoff mass", kg(number(s, "liftoff_mass_kg"))});
  rows.push_back({"structural / propellant fraction of liftoff mass",
                  num(number(s, "structural_fraction"), "{:.4f}") + " / " + num(number(s, "propellant_fraction"), "{:.4f}")});
  rows.push_back({"inert mass still attached / propellant unused / propellant dropped",
                  kg(number(s, "attached_inert_mass_kg")) + " / " + kg(number(s, "unused_propellant_kg")) + " / " +
                      kg(number(s, "dropped_propellant_kg"))});
  rows.push_back({"burnout", fmt::format("{} s, {} km, {} m/s", num(number(burnout, "time_s"), "{:.2f}"),
                                         num(number(burnout, "altitude_m") / 1000, "{:.2f}"),
                                         num(number(burnout, "speed_m_s"), "{:.1f}"))});
  rows.push_back({"circularisation", fmt::format("Δv {} m/s, {} (circular speed {} m/s)",
                                                 num(number(orbit, "circularisation_delta_v_m_s"), "{:.1f}"),
                                                 kg(number(orbit, "circularisation_propellant_kg")),
                                                 num(number(orbit, "circular_speed_m_s"), "{:.1f}"))});
  if (orbit.contains("perigee_altitude_m") && orbit["perigee_altitude_m"].is_number())
    rows.push_back({"orbit after insertion (perigee / apogee)",
                    num(number(orbit, "perigee_altitude_m") / 1000, "{:.3f}") + " / " +
                        num(number(orbit, "apogee_altitude_m") / 1000, "{:.3f}") + " km"});
  if (s.contains("globe") && s["globe"].is_object()) {
    // The globe model's site and planes (docs/config.md).
    const json& g = s["globe"];
    rows.push_back({"launch site (globe model)",
                    fmt::format("{} deg, {} deg; azimuth {} deg; Earth turning at {} rad/s",
                                num(number(g, "latitude_deg"), "{:.3f}"), num(number(g, "longitude_deg"), "{:.3f}"),
                                num(number(g, "launch_azimuth_deg"), "{:.3f}"),
                                num(number(g, "earth_rotation_rate_rad_s"), "{:.4e}"))});
    if (g.contains("inclination_deg") && g["inclination_deg"].is_number())
      rows.push_back({"orbit inclination", num(number(g, "inclination_deg"), "{:.3f}") + " deg"});
    rows.push_back({"the site's rotation", fmt::format("{} m/s, {} % of the final specific kinetic energy",
                                                       num(number(g, "earth_rotation_speed_m_s"), "{:.1f}"),
                                                       num(100.0 * number(g, "rotation_share_of_final_kinetic_energy"), "{:.3f}"))});
  }
  rows.push_back({"maximum dynamic pressure", num(number(s, "max_dynamic_pressure_pa") / 1000, "{:.2f}") + " kPa"});
  rows.push_back({"maximum axial acceleration", num(number(s, "max_axial_accel_g"), "{:.2f}") + " g"});
  if (s.contains("resimulation")) {
    const json& r = s["resimulation"];
    rows.push_back({"re-flight of the optimum with the exact models",
                    fmt::format("altitude error {} m, speed error {} m/s, final mass {:+.2f} kg",
                                num(number(r, "altitude_error_m"), "{:.1f}"), num(number(r, "speed_error_m_s"), "{:.3f}"),
                                number(r, "final_mass_difference_kg"))});
  }
  page.table({"quantity", "value"}, rows, "summary");

  page.heading("Events");
  std::vector<std::vector<std::string>> events;
  for (const json& e : s.at("events"))
    events.push_back({e.value("name", std::string()), num(number(e, "time_s"), "{:.2f}"),
                      num(number(e, "altitude_m") / 1000, "{:.3f}"), num(number(e, "speed_m_s"), "{:.1f}"),
                      num(number(e, "downrange_m") / 1000, "{:.2f}"), num(number(e, "mass_kg"), "{:.1f}")});
  page.table({"event", "time (s)", "altitude (km)", "speed (m/s)", "downrange (km)", "mass (kg)"}, events, "events");

  page.heading("Mass fractions of the liftoff mass (eqs 14-34)");
  std::vector<std::string> header{"fraction", "second-law analysis (Fig 5.7)", "velocity-change analysis (Fig 5.8)"};
  std::vector<const json*> columns{&s.at("lambda"), &s.at("lambda_velocity_change")};
  if (s.contains("lambda_eqs_24_26")) {
    header.push_back("eqs 24-26 as written");
    columns.push_back(&s["lambda_eqs_24_26"]);
  }
  if (s.contains("lambda_optimal_nlp")) {
    header.push_back("the NLP's own ledger");
    columns.push_back(&s["lambda_optimal_nlp"]);
  }
  std::vector<std::vector<std::string>> lambda_table = lambda_rows(columns);
  std::vector<std::string> dropped_ke{"dropped stages' kinetic energy (closes eqs 24-26 for a staged vehicle)"};
  for (const json* c : columns)
    dropped_ke.push_back(c->contains("dropped_kinetic_share") ? num(number(*c, "dropped_kinetic_share"), "{:.5f}") : "—");
  lambda_table.insert(lambda_table.begin() + 4, dropped_ke);
  page.table(header, lambda_table, "lambda");
  page.note("Second-law analysis: the thesis's Appendix A allocation of each instant's propellant to kinetic and "
            "potential energy (dm/(H + V^2/2)), the split its figures show. Eqs 24-26 as written: each energy "
            "integral over H m_i, the potential integral over every mass while it flew.");
  const std::optional<ThesisReference> thesis = thesis_reference(s.value("mission", std::string()));
  if (thesis && !thesis->mass_fractions.empty()) {
    std::vector<std::vector<std::string>> t;
    for (const ThesisFigure& f : thesis->mass_fractions) {
      const double here = f.quantity == "structural fraction" ? number(s, "structural_fraction") : number(s, "propellant_fraction");
      t.push_back({f.quantity, num(here, "{:.4f}"), num(f.value, "{:.3f}"), f.source});
    }
    page.paragraph("The thesis's figures for the " + thesis->vehicle + " vehicle:");
    page.table({"quantity", "this run", "thesis", "source"}, t, "thesis");
  }

  const json& e = s.at("energy");
  // Each energy with the prefix its own size asks for (182 GJ, not 0.182 TJ).
  const auto energy = [](double v) {
    if (!std::isfinite(v)) return std::string("—");
    const Scale unit = si_scale(std::abs(v), "J");
    return num(v / unit.factor, "{:.4g}") + " " + unit.unit;
  };
  const double fuel = number(e, "fuel_J");
  const auto share = [](double part, double whole) { return whole != 0 ? num(100.0 * part / whole, "{:.2f}") + " %" : "—"; };
  page.heading("On-board energy (eq 14)");
  page.table({"term", "energy", "share of the fuel energy"},
             {{"fuel energy spent", energy(fuel), share(fuel, fuel)},
              {"kinetic energy gained", energy(number(e, "kinetic_J")), share(number(e, "kinetic_J"), fuel)},
              {"potential energy gained", energy(number(e, "potential_J")), share(number(e, "potential_J"), fuel)},
              {"lost work (irreversibilities)", energy(number(e, "lost_work_J")), share(number(e, "lost_work_J"), fuel)},
              {"energy of the dropped masses", energy(number(e, "dropped_mass_J")), share(number(e, "dropped_mass_J"), fuel)},
              {"closure of eq 14 (relative)", num(number(e, "closure_rel"), "{:.2e}"), ""},
              {"mission efficiency η", num(number(s, "eta_mission"), "{:.4f}"), ""}},
             "energy");

  const json& losses = s.at("losses_J");
  const double lost = number(e, "lost_work_J");
  page.heading("Lost work by mechanism");
  page.table({"mechanism", "lost work", "share of the lost work"},
             {{"exhaust (kinetic energy left in the jet)", energy(number(losses, "exhaust")), share(number(losses, "exhaust"), lost)},
              {"drag", energy(number(losses, "drag")), share(number(losses, "drag"), lost)},
              {"steering (thrust off the velocity)", energy(number(losses, "steering")), share(number(losses, "steering"), lost)},
              {"air-breather cycle", energy(number(losses, "airbreather_cycle")), share(number(losses, "airbreather_cycle"), lost)},
              {"other", energy(number(losses, "other")), share(number(losses, "other"), lost)}},
             "losses");

  const json& dv = s.at("delta_v_m_s");
  page.heading("Delta-v budget");
  page.table({"term", "m/s"},
             {{"ideal (rocket equation over the burned propellant)", num(number(dv, "ideal"), "{:.1f}")},
              {"achieved (change of speed)", num(number(dv, "achieved"), "{:.1f}")},
              {"gravity loss", num(number(dv, "gravity"), "{:.1f}")},
              {"drag loss", num(number(dv, "drag"), "{:.1f}")},
              {"steering loss", num(number(dv, "steering"), "{:.1f}")}},
             "delta_v");

  page.heading("Lost work per stage: eq 81 beside the integral");
  std::vector<std::vector<std::string>> stages;
  for (const json& st : s.at("stages")) {
    const double integral = number(st, "lost_work_integrated_J"), eq81 = number(st, "lost_work_eq81_J");
    stages.push_back({st.value("name", std::string()), kg(number(st, "dm_kg")), num(number(st, "Vi_m_s"), "{:.1f}"),
                      num(number(st, "Vf_m_s"), "{:.1f}"), num(number(st, "hi_m") / 1000, "{:.2f}"),
                      num(number(st, "hf_m") / 1000, "{:.2f}"), energy(integral), energy(number(st, "airbreather_cycle_J")),
                      energy(eq81), integral != 0 ? num(eq81 / integral, "{:.4f}") : "—"});
  }
  page.table({"stage", "propellant burned", "Vi (m/s)", "Vf (m/s)", "hi (km)", "hf (km)", "lost work, integrated",
              "of which air-breather cycle", "lost work, eq 81", "eq 81 / integral"},
             stages, "stages");
  page.note("Only the air-breather cycle term can be negative: eq 54's ideal nozzle expands the captured air to 0 K "
            "and spends its enthalpy as jet power (a model artefact, not a second-law result).");
  if (thesis && !thesis->lost_work_eq81.empty()) {
    std::vector<std::vector<std::string>> t;
    for (const ThesisFigure& f : thesis->lost_work_eq81) t.push_back({f.quantity, energy(f.value), f.source});
    page.paragraph("The thesis's eq 81 on the published " + thesis->vehicle + " stage data:");
    page.table({"stage", "lost work, eq 81", "source"}, t, "thesis_eq81");
  }

  if (optimum) {
    std::vector<std::vector<std::string>> solver;
    flatten(s["solver"], "", solver);
    page.heading("Solver");
    page.table({"quantity", "value"}, solver, "solver");
  }
  if (tuned) {
    std::vector<std::vector<std::string>> values;
    for (auto it = s["tuned"].begin(); it != s["tuned"].end(); ++it) values.push_back({it.key(), scalar_text(*it)});
    page.heading("Tuned parameters");
    page.paragraph(fmt::format("NLopt {} after {} evaluations.", scalar_text(s.value("algorithm", json())),
                               scalar_text(s.value("evaluations", json()))));
    page.table({"key", "tuned value"}, values, "tuned");
  }
  if (s.contains("warnings") && !s["warnings"].empty()) {
    page.heading("Warnings");
    std::string list = "<ul>\n";
    for (const json& w : s["warnings"]) list += "<li>" + html_escape(scalar_text(w)) + "</li>\n";
    page.raw(list + "</ul>\n");
  }
  if (fs::exists(run_dir + "/trajectory.csv")) {
    add_figures(page, report, run_dir, {"trajectory.csv"}, mission_plots(s, read_csv(run_dir + "/trajectory.csv")));
  } else if (tuned && fs::exists(run_dir + "/tune_history.csv")) {
    const CsvTable history = read_csv(run_dir + "/tune_history.csv");
    const std::string objective = fmt::format("${}", history.number("objective_kg"));
    const std::string feasible = fmt::format("${}", history.number("feasible"));
    add_figures(page, report, run_dir, {"tune_history.csv"},
                {{"tune_history", "Mass in orbit of each trial of the search (failed trials left out)",
                  fmt::format("set datafile separator ','\nset grid\nset xlabel 'trial'\nset ylabel 'mass in orbit (kg)'\n"
                              "plot 'tune_history.csv' every ::1 using 1:({} > 0 ? {} : NaN) with points pt 7 ps 0.6 notitle\n",
                              feasible, objective)}});
  } else {
    page.note("No trajectory.csv in the folder: no figures.");
  }
}

void comparison_page(const std::string& run_dir, const json& c, Page& page, HtmlReport& report, std::string& subtitle) {
  subtitle = "compare: hand-tuned guidance, NLopt-tuned guidance and the Ipopt optimum of one mission file";
  struct Column {
    const char* key;
    const char* title;
  };
  static constexpr Column kColumns[] = {{"hand_tuned", "hand-tuned"}, {"tuned", "NLopt-tuned"}, {"optimal", "Ipopt-optimal"}};
  const auto row = [&](const std::string& label, const std::function<std::string(const json&)>& cell) {
    std::vector<std::string> r{label};
    for (const Column& k : kColumns) r.push_back(c.contains(k.key) ? cell(c[k.key]) : "—");
    return r;
  };
  std::vector<std::vector<std::string>> rows{
      row("orbit reached", [](const json& j) { return j.value("reached_orbit", false) ? std::string("yes") : std::string("no"); }),
      row("mass in orbit", [](const json& j) { return kg(number(j, "final_mass_kg")); }),
      row("mass at the end of the flight", [](const json& j) { return kg(number(j, "simulated_final_mass_kg")); }),
      row("of which stages the plan drops (attached at burnout)", [](const json& j) { return kg(number(j, "stranded_mass_kg")); }),
      row("payload capability", [](const json& j) {
        return j.contains("payload_capability_kg") && j["payload_capability_kg"].is_number() ? kg(number(j, "payload_capability_kg"))
                                                                                              : std::string("—");
      }),
      row("unused propellant in orbit", [](const json& j) { return kg(number(j, "payload_margin_kg")); }),
      row("time to orbit", [](const json& j) { return num(number(j, "time_to_orbit_s"), "{:.2f}") + " s"; }),
      row("maximum dynamic pressure", [](const json& j) { return num(number(j, "max_dynamic_pressure_pa") / 1000, "{:.2f}") + " kPa"; }),
      row("maximum axial acceleration", [](const json& j) { return num(number(j, "max_axial_accel_g"), "{:.2f}") + " g"; })};
  for (const auto& [label, key] : {std::pair{"λ_P,KE", "P_KE"}, std::pair{"λ_P,PE", "P_PE"}, std::pair{"λ_P,LOSS", "P_LOSS"},
                                   std::pair{"λ_UP", "UP"}, std::pair{"λ_D", "D"}, std::pair{"λ_PL", "PL"}})
    rows.push_back(row(label, [key = key](const json& j) {
      return j.contains("lambda") ? num(number(j["lambda"], key), "{:.5f}") : std::string("—");
    }));
  rows.push_back(row("lost work", [](const json& j) {
    return j.contains("energy") ? num(number(j["energy"], "lost_work_J") / 1e9, "{:.4g}") + " GJ" : std::string("—");
  }));
  page.heading("Comparison");
  page.table({"quantity", "hand-tuned", "NLopt-tuned", "Ipopt-optimal"}, rows, "comparison");
  if (c.contains("tuned") && c["tuned"].contains("tuned")) {
    std::vector<std::vector<std::string>> tuned;
    for (auto it = c["tuned"]["tuned"].begin(); it != c["tuned"]["tuned"].end(); ++it)
      tuned.push_back({it.key(), scalar_text(*it)});
    page.heading("Tuned parameters");
    page.paragraph(fmt::format("NLopt {} after {} evaluations of the hand-tuned flight.",
                               c["tuned"].value("algorithm", std::string("?")), scalar_text(c["tuned"].value("evaluations", json()))));
    page.table({"key", "tuned value"}, tuned, "tuned");
  }
  if (c.contains("optimal")) {
    const json& o = c["optimal"];
    page.heading("Optimum");
    if (o.contains("error") && !o["error"].is_null()) page.paragraph("No optimum: " + scalar_text(o["error"]));
    if (o.contains("solver")) {
      std::vector<std::vector<std::string>> solver;
      flatten(o["solver"], "", solver);
      page.table({"quantity", "value"}, solver, "solver");
    }
  }
  std::vector<OverlayRun> runs;
  std::vector<std::string> files;
  for (const Column& k : kColumns) {
    const std::string file = std::string(k.key) + ".csv";
    if (!fs::exists(run_dir + "/" + file) || read_csv(run_dir + "/" + file).rows() == 0) continue;
    runs.push_back({file, k.title, c.contains(k.key) && c[k.key].contains("energy") ? number(c[k.key]["energy"], "fuel_J") : 0.0});
    files.push_back(file);
  }
  if (runs.empty()) {
    page.note("No trajectory files (hand_tuned.csv, tuned.csv, optimal.csv) in the folder: no overlays.");
    return;
  }
  add_figures(page, report, run_dir, files, comparison_plots(runs, read_csv(run_dir + "/" + files.front())));
}

void optimum_page(const std::string& run_dir, const json& s, Page& page, HtmlReport& report, std::string& subtitle) {
  subtitle = "optimize: " + s.value("kind", std::string("optimum"));
  std::vector<std::vector<std::string>> rows;
  json rest = s;
  for (const char* key : {"solver", "final_point", "lambda"}) rest.erase(key);
  flatten(rest, "", rows);
  page.heading("Summary");
  page.table({"quantity", "value"}, rows, "summary");
  if (s.contains("lambda")) {
    page.heading("Mass fractions of the liftoff mass (eqs 14-34)");
    page.table({"fraction", "the NLP's ledger"}, lambda_rows({&s["lambda"]}), "lambda");
  }
  if (s.contains("final_point")) {
    std::vector<std::vector<std::string>> fin;
    flatten(s["final_point"], "", fin);
    page.heading("Final point");
    page.table({"variable", "value"}, fin, "final_point");
  }
  if (s.contains("solver")) {
    std::vector<std::vector<std::string>> solver;
    flatten(s["solver"], "", solver);
    page.heading("Solver");
    page.table({"quantity", "value"}, solver, "solver");
  }
  if (!fs::exists(run_dir + "/trajectory.csv")) return;
  add_figures(page, report, run_dir, {"trajectory.csv"}, column_plots(read_csv(run_dir + "/trajectory.csv"), "trajectory.csv"));
}

void study_page(const std::string& run_dir, const json& s, Page& page, HtmlReport& report, std::string& subtitle) {
  subtitle = fmt::format("study: {} of {} ({}, {})", s.value("design", std::string("sweep")) == "monte_carlo" ? "Monte Carlo" : "sweep",
                         s.value("mission", std::string("?")), s.value("command", std::string("?")),
                         fmt::format("{} cases", s.value("cases", 0)));
  page.heading("Summary");
  std::vector<std::vector<std::string>> rows = {
      {"study file", s.value("study", std::string())},
      {"mission file", s.value("mission", std::string())},
      {"command per case", s.value("command", std::string())},
      {"cases", std::to_string(s.value("cases", 0))},
      {"finished", std::to_string(s.value("finished", 0))},
      {"succeeded", std::to_string(s.value("succeeded", 0))},
      {"failure rate", fmt::format("{:.1f} %", 100.0 * s.value("failure_rate", 0.0))}};
  if (s.value("interrupted", false)) rows.push_back({"interrupted", "yes: the statistics are of the finished cases"});
  if (s.contains("seed")) rows.push_back({"seed", s["seed"].dump()});
  page.table({"quantity", "value"}, rows, "summary");
  if (s.contains("keys")) {
    std::vector<std::vector<std::string>> keys;
    for (const auto& k : s["keys"]) {
      std::string design;
      if (k.contains("values")) design = fmt::format("{} values, {} to {}", k["values"].size(), k["values"].front().dump(), k["values"].back().dump());
      else if (k.contains("sigma")) design = fmt::format("normal, sigma {} ({})", k["sigma"].dump(), k.value("relative", true) ? "relative" : "absolute");
      else if (k.contains("bounds")) design = fmt::format("uniform on [{}, {}] ({})", k["bounds"][0].dump(), k["bounds"][1].dump(), k.value("relative", true) ? "relative" : "absolute");
      keys.push_back({k.value("key", std::string()), k.contains("nominal") ? fmt::format("{:.6g}", k["nominal"].get<double>()) : "", design});
    }
    page.heading("Varied keys");
    page.table({"key", "file value", "design"}, keys, "keys");
  }
  if (s.contains("failure_reasons") && !s["failure_reasons"].empty()) {
    std::vector<std::vector<std::string>> reasons;
    for (const auto& [reason, count] : s["failure_reasons"].items()) reasons.push_back({reason, count.dump()});
    page.heading("Failures by reason");
    page.table({"reason", "cases"}, reasons, "failures");
  }
  if (s.contains("outputs")) {
    std::vector<std::vector<std::string>> stats;
    for (const auto& [name, o] : s["outputs"].items()) {
      if (o.value("count", 0) == 0) continue;
      auto v = [&](const char* key) { return fmt::format("{:.6g}", o[key].get<double>()); };
      stats.push_back({name, o["count"].dump(), v("mean"), v("std"), v("p1"), v("p50"), v("p99"), v("min"), v("max")});
    }
    page.heading("Statistics over the cases that succeeded");
    page.table({"output", "count", "mean", "std", "p1", "p50", "p99", "min", "max"}, stats, "statistics");
  }
  const StudyTable t = parse_results(read_bytes(run_dir + "/results.csv"), run_dir + "/results.csv");
  std::vector<std::string> header = {"case"};
  header.insert(header.end(), t.input_columns.begin(), t.input_columns.end());
  header.insert(header.end(), {"status", "mass in orbit (kg)", "payload capability (kg)", "λ_P,LOSS", "reason"});
  std::vector<StudyRow> sorted = t.rows;
  std::sort(sorted.begin(), sorted.end(), [](const StudyRow& a, const StudyRow& b) { return a.index < b.index; });
  auto output = [&](const StudyRow& r, const std::string& name) {
    const auto it = std::find(t.output_columns.begin(), t.output_columns.end(), name);
    const std::size_t i = static_cast<std::size_t>(it - t.output_columns.begin());
    return it == t.output_columns.end() || i >= r.outputs.size() || !std::isfinite(r.outputs[i]) ? std::string()
                                                                                                 : fmt::format("{:.6g}", r.outputs[i]);
  };
  std::vector<std::vector<std::string>> cases;
  for (std::size_t k = 0; k < sorted.size() && k < 200; ++k) {
    const StudyRow& r = sorted[k];
    std::vector<std::string> row = {std::to_string(r.index)};
    for (double x : r.inputs) row.push_back(fmt::format("{:.8g}", x));
    row.insert(row.end(), {r.ok ? "ok" : "failed", output(r, "mass_in_orbit_kg"), output(r, "payload_capability_kg"),
                           output(r, "lambda_P_LOSS"), r.reason});
    cases.push_back(std::move(row));
  }
  page.heading(sorted.size() > 200 ? fmt::format("Cases (the first 200 of {}; all in results.csv)", sorted.size()) : "Cases");
  page.table(header, cases, "cases");
  add_figures(page, report, run_dir, {"results.csv"}, study_plots(plot_request(s), t, "results.csv"));
}

}  // namespace

HtmlReport html_report(const std::string& run_dir, const std::string& version) {
  const RunFolder folder = read_run_folder(run_dir);
  const json& data = folder.data;
  const std::string& file = folder.file;
  HtmlReport report;
  Page page;
  std::string subtitle, title;
  try {
    title = data.value("mission", data.value("name", std::string("ascentopt run")));
    // A study is named by its own name: (its mission is in the subtitle).
    if (folder.kind == RunFolderKind::study && data.contains("name") && data["name"].is_string())
      title = data["name"].get<std::string>();
    switch (folder.kind) {
      case RunFolderKind::flight: flight_page(run_dir, data, page, report, subtitle); break;
      case RunFolderKind::comparison: comparison_page(run_dir, data, page, report, subtitle); break;
      case RunFolderKind::optimum: optimum_page(run_dir, data, page, report, subtitle); break;
      case RunFolderKind::study: study_page(run_dir, data, page, report, subtitle); break;
    }
  } catch (const json::exception& e) {
    throw ReportInputError(file + ": not a file ascentopt wrote (" + e.what() + ")");
  }
  report.html = page.html(title, subtitle, "ascentopt " + version + " report of " + fs::absolute(run_dir).lexically_normal().string());
  return report;
}

std::string write_html_report(const std::string& run_dir, const std::string& version, const std::string& out_file) {
  const std::string path = out_file.empty() ? run_dir + "/report.html" : out_file;
  write_file_atomically(path, html_report(run_dir, version).html);
  return path;
}

}  // namespace ascentopt::problems
