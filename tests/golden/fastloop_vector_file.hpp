// The fast loop's golden-vector file (tests/golden/fastloop_vectors.txt): one line per tick,
//   <scenario> <tick> <run> <clear> <adc0..5> <has_setpoint> [<target0..5> <rate0..5> <ff0..5>]
//   | <duty0..5> <position0..5> <velocity0..5> <reference0..5>
//     <invalid> <open_pot> <tracking> <stale> <saturated> <soft_limited> <primed> <holding>
// every fixed-point value as its raw integer; '#' starts a comment line.
// Written by fastloop_vectors --write and read by every bench that replays it (the C++
// check, the RTL testbench, the netlist testbench), so that they read one format.
#pragma once

#include <cstdio>

#include "fastloop/fast_loop.hpp"

namespace stewart::golden {

struct FastVector {
  int scenario = 0;
  long tick = 0;
  bool run = false;
  bool clear = false;
  fastloop::FastInputs in{};  // in.run is not stored there: see run
  fastloop::FastOutputs out{};
};

// One line of the file, newline included.
void write_fast_vector(std::FILE* f, const FastVector& v);

// Every output field equal, bit for bit.
bool same_outputs(const fastloop::FastOutputs& a, const fastloop::FastOutputs& b);

// Reads the file a line at a time. A malformed line stops the reader: what() names the file,
// the line and the part (inputs or outputs) that did not parse.
class FastVectorReader {
 public:
  enum class Next { kVector, kEnd, kMalformed };

  explicit FastVectorReader(const char* path);
  ~FastVectorReader();
  FastVectorReader(const FastVectorReader&) = delete;
  FastVectorReader& operator=(const FastVectorReader&) = delete;

  bool opened() const { return file_ != nullptr; }
  Next next(FastVector& v);
  const char* what() const { return what_; }

 private:
  std::FILE* file_;
  const char* path_;
  long line_no_ = 0;
  char what_[256] = {};
};

}  // namespace stewart::golden
