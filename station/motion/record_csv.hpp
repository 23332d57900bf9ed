// The CSV records the motion sources read (earthquake records, vehicle cues): a line's
// cells, a uniform time column's step, and a file read whole with its path in any error.
#pragma once

#include <sstream>
#include <string>
#include <vector>

namespace stewart::motion {

// The cells of one line, split at commas, each trimmed of blanks.
std::vector<std::string> csv_cells(const std::string& line);

// A record's lines one by one as cells, blank lines and '#' comments skipped; line() is the
// 1-based number of the last line given, for errors.
class CsvLines {
 public:
  explicit CsvLines(const std::string& text) : in_(text) {}
  bool next(std::vector<std::string>& cells);
  int line() const { return line_; }

 private:
  std::istringstream in_;
  int line_ = 0;
};

// The step of a time column that must be uniform to 0.1 % of it, with at least `min_rows`
// rows. False with `error`: too few rows, time not increasing, or the first row off the step.
bool uniform_step(const std::vector<double>& t, std::size_t min_rows, double& dt_s, std::string& error);

// The file's text; false with "cannot read PATH".
bool read_text(const std::string& path, std::string& text, std::string& error);

// Reads `path` and parses it with parse(text, error); an error then starts with the path.
template <class Parse>
bool load_record(const std::string& path, Parse parse, std::string& error) {
  std::string text;
  if (!read_text(path, text, error)) return false;
  if (!parse(text, error)) {
    error = path + ": " + error;
    return false;
  }
  return true;
}

}  // namespace stewart::motion
