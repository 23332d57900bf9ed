// A number written in a command line's text (X,Y,Z lists, fault specs, numbers kept as text
// so that an error can name the argument).
#pragma once

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>

namespace stewart::apps {

// The whole of `s` as a finite number (no trailing characters, no inf or nan).
inline bool parse_number(const std::string& s, double& out) {
  errno = 0;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return !s.empty() && errno == 0 && end == s.c_str() + s.size() && std::isfinite(out);
}

}  // namespace stewart::apps
