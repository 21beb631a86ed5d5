#pragma once
// A numeric CSV file as columns: the result files (trajectory.csv and the
// comparison's trajectories) read back by the report. A field that is not a
// number (a quoted phase name, an empty effectiveness) reads as NaN.
#include <stdexcept>
#include <string>
#include <vector>

namespace ascentopt::problems {

// A run folder's file that the report cannot read: missing, malformed, or
// without a column the report needs. The message names the file.
class ReportInputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct CsvTable {
  std::string path;
  std::vector<std::string> header;
  std::vector<std::vector<double>> columns;  // columns[i][row]

  std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
  bool has(const std::string& name) const;
  // 1-based column number, as gnuplot's `using` counts; throws
  // ReportInputError naming the file when the column is absent.
  int number(const std::string& name) const;
  const std::vector<double>& column(const std::string& name) const;
  // The largest |value| of the column, NaNs skipped (0 for an empty column).
  double max_abs(const std::string& name) const;
};

CsvTable parse_csv(const std::string& text, const std::string& path);
CsvTable read_csv(const std::string& path);

}  // namespace ascentopt::problems
