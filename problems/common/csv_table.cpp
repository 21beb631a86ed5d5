#include "problems/common/csv_table.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

namespace ascentopt::problems {

namespace {

// Splits one CSV line; quotes group commas and are removed.
std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    else if (c == ',' && !quoted) fields.emplace_back();
    else if (c != '\r') fields.back() += c;
  }
  return fields;
}

double to_number(const std::string& field) {
  if (field.empty()) return std::numeric_limits<double>::quiet_NaN();
  char* end = nullptr;
  const double v = std::strtod(field.c_str(), &end);
  return end == field.c_str() + field.size() ? v : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

bool CsvTable::has(const std::string& name) const {
  for (const auto& h : header)
    if (h == name) return true;
  return false;
}

int CsvTable::number(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i) + 1;
  throw ReportInputError(path + ": no column '" + name + "' (was the folder written by another version of ascentopt?)");
}

const std::vector<double>& CsvTable::column(const std::string& name) const {
  return columns[static_cast<std::size_t>(number(name) - 1)];
}

double CsvTable::max_abs(const std::string& name) const {
  double m = 0.0;
  for (double v : column(name))
    if (std::isfinite(v)) m = std::max(m, std::abs(v));
  return m;
}

CsvTable parse_csv(const std::string& text, const std::string& path) {
  CsvTable t;
  t.path = path;
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || line.empty()) throw ReportInputError(path + ": empty file (no header line)");
  t.header = split_fields(line);
  t.columns.assign(t.header.size(), {});
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> fields = split_fields(line);
    if (fields.size() != t.header.size())
      throw ReportInputError(path + ":" + std::to_string(line_number) + ": " + std::to_string(fields.size()) +
                             " fields, the header has " + std::to_string(t.header.size()));
    for (std::size_t i = 0; i < fields.size(); ++i) t.columns[i].push_back(to_number(fields[i]));
  }
  return t;
}

CsvTable read_csv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ReportInputError(path + ": cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_csv(text.str(), path);
}

}  // namespace ascentopt::problems
