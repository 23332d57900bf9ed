#include "motion/record_csv.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace stewart::motion {

std::vector<std::string> csv_cells(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) {
    const auto b = cell.find_first_not_of(" \t\r");
    const auto e = cell.find_last_not_of(" \t\r");
    out.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
  }
  return out;
}

bool CsvLines::next(std::vector<std::string>& cells) {
  std::string text;
  while (std::getline(in_, text)) {
    ++line_;
    const auto first = text.find_first_not_of(" \t\r");
    if (first == std::string::npos || text[first] == '#') continue;
    cells = csv_cells(text);
    return true;
  }
  return false;
}

bool uniform_step(const std::vector<double>& t, std::size_t min_rows, double& dt_s, std::string& error) {
  if (t.size() < min_rows) {
    error = "fewer than " + std::to_string(min_rows) + " rows";
    return false;
  }
  const double dt = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  if (!(dt > 0.0)) {
    error = "time does not increase";
    return false;
  }
  for (std::size_t k = 1; k < t.size(); ++k) {
    if (std::fabs((t[k] - t[k - 1]) - dt) > 1e-3 * dt) {
      error = "time is not uniform at row " + std::to_string(k + 1) + " (resample the record first)";
      return false;
    }
  }
  dt_s = dt;
  return true;
}

bool read_text(const std::string& path, std::string& text, std::string& error) {
  std::ifstream f(path);
  if (!f) {
    error = "cannot read " + path;
    return false;
  }
  std::stringstream ss;
  ss << f.rdbuf();
  text = ss.str();
  return true;
}

}  // namespace stewart::motion
