#include "problems/study/study_plots.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace ascentopt::problems {

namespace {

std::string file_stem(const std::string& name) {
  std::string safe;
  for (char c : name) safe += std::isalnum(static_cast<unsigned char>(c)) || c == '_' ? c : '-';
  return safe;
}

// 1-based gnuplot column of a results column; 0 when absent.
int column_number(const StudyTable& t, const std::string& name) {
  for (std::size_t i = 0; i < t.input_columns.size(); ++i)
    if (t.input_columns[i] == name) return static_cast<int>(i) + 2;
  for (std::size_t i = 0; i < t.output_columns.size(); ++i)
    if (t.output_columns[i] == name) return static_cast<int>(t.input_columns.size() + i) + 3;
  return 0;
}

std::vector<double> values_of(const StudyTable& t, const std::string& name) {
  std::vector<double> v;
  for (std::size_t i = 0; i < t.input_columns.size(); ++i)
    if (t.input_columns[i] == name)
      for (const StudyRow& r : t.rows)
        if (r.ok && std::isfinite(r.inputs[i])) v.push_back(r.inputs[i]);
  for (std::size_t i = 0; i < t.output_columns.size(); ++i)
    if (t.output_columns[i] == name)
      for (const StudyRow& r : t.rows)
        if (r.ok && i < r.outputs.size() && std::isfinite(r.outputs[i])) v.push_back(r.outputs[i]);
  return v;
}

constexpr const char* kHeader = "set datafile separator ','\nset grid\n";

}  // namespace

StudyPlotRequest plot_request(const StudySpec& spec) {
  StudyPlotRequest r;
  r.monte_carlo = spec.monte_carlo;
  for (const StudyKey& k : spec.keys) r.inputs.push_back(k.name);
  r.outputs = spec.plot_outputs;
  if (spec.scatter) r.scatter = {(*spec.scatter)[0], (*spec.scatter)[1]};
  return r;
}

StudyPlotRequest plot_request(const nlohmann::json& summary) {
  StudyPlotRequest r;
  r.monte_carlo = summary.value("design", "") == "monte_carlo";
  if (summary.contains("keys"))
    for (const auto& k : summary["keys"]) r.inputs.push_back(k.value("key", ""));
  if (summary.contains("plots")) {
    r.outputs = summary["plots"].value("outputs", std::vector<std::string>{});
    r.scatter = summary["plots"].value("scatter", std::vector<std::string>{});
  }
  return r;
}

std::vector<Plot> study_plots(const StudyPlotRequest& req, const StudyTable& t, const std::string& file) {
  std::vector<Plot> plots;
  for (const std::string& out : req.outputs) {
    const int y = column_number(t, out);
    if (y == 0) continue;
    if (req.monte_carlo) {
      std::vector<double> v = values_of(t, out);
      if (v.size() < 2) continue;
      const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
      const int bins = std::clamp(static_cast<int>(std::sqrt(static_cast<double>(v.size()))), 5, 40);
      const double width = *hi > *lo ? (*hi - *lo) / bins : std::max(std::abs(*lo) * 1e-6, 1e-12);
      plots.push_back({"histogram_" + file_stem(out),
                       fmt::format("{}: {} successful samples in {} bins", out, v.size(), bins),
                       fmt::format("{}set style fill solid 0.6 border lc rgb 'black'\nset xlabel '{}' noenhanced\n"
                                   "set ylabel 'samples'\nw = {:.17g}\nlo = {:.17g}\n"
                                   "bin(x) = lo + w * (floor((x - lo) / w) + 0.5)\nset boxwidth w\n"
                                   "plot '{}' every ::1 using (bin(${})):(1.0) smooth frequency with boxes lc rgb '#1f77b4' notitle\n",
                                   kHeader, out, width, *lo, file, y),
                       700, 420});
    } else {
      for (const std::string& in : req.inputs) {
        const int x = column_number(t, in);
        if (x == 0) continue;
        // Rows are in the order the cases finished: smooth unique sorts each
        // series by x. A second swept key draws one line per value.
        std::vector<std::string> others;
        for (const std::string& o : req.inputs)
          if (o != in) others.push_back(o);
        std::string plot;
        if (others.empty()) {
          plot = fmt::format("'{}' every ::1 using {}:{} smooth unique with linespoints lw 2 pt 7 lc rgb '#1f77b4' notitle", file, x, y);
        } else {
          std::vector<double> levels;
          if (others.size() == 1) {
            levels = values_of(t, others.front());
            std::sort(levels.begin(), levels.end());
            levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
          }
          if (others.size() == 1 && levels.size() <= 10) {
            const int o = column_number(t, others.front());
            for (std::size_t k = 0; k < levels.size(); ++k)
              plot += fmt::format("{}'{}' every ::1 using {}:(abs(${} - ({:.17g})) <= 1e-9 * abs({:.17g}) + 1e-300 ? ${} : NaN) "
                                  "smooth unique with linespoints lw 2 pt 7 lc {} title '{} = {:.6g}' noenhanced",
                                  k ? ", " : "", file, x, o, levels[k], levels[k], y, k + 1, others.front(), levels[k]);
          } else {
            plot = fmt::format("'{}' every ::1 using {}:{} with points pt 7 lc rgb '#1f77b4' notitle", file, x, y);
          }
        }
        plots.push_back({"sweep_" + file_stem(out) + "_vs_" + file_stem(in), out + " against " + in,
                         fmt::format("{}set xlabel '{}' noenhanced\nset ylabel '{}' noenhanced\nset key outside right\nplot {}\n",
                                     kHeader, in, out, plot),
                         760, 420});
      }
    }
  }
  if (req.scatter.size() == 2) {
    const int x = column_number(t, req.scatter[0]), y = column_number(t, req.scatter[1]);
    if (x && y)
      plots.push_back({"scatter_" + file_stem(req.scatter[1]) + "_vs_" + file_stem(req.scatter[0]),
                       req.scatter[1] + " against " + req.scatter[0] + ", one point per successful case",
                       fmt::format("{}set xlabel '{}' noenhanced\nset ylabel '{}' noenhanced\n"
                                   "plot '{}' every ::1 using {}:{} with points pt 7 ps 0.5 lc rgb '#d62728' notitle\n",
                                   kHeader, req.scatter[0], req.scatter[1], file, x, y),
                       700, 520});
  }
  return plots;
}

std::vector<std::string> plot_study(const std::string& dir, const StudyPlotRequest& req) {
  std::ifstream in(dir + "/results.csv", std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  const StudyTable t = parse_results(s.str(), dir + "/results.csv");
  return render_plots(dir, "study.gp", study_plots(req, t, "results.csv"), PlotFormat::png);
}

}  // namespace ascentopt::problems
