// run.csv of a SIL run (stewart_sim --out DIR): one row per slow step of the scenario, the
// true, estimated and reference state, the legs, the duties and forces, mode and faults,
// and the two errors of docs/architecture.md 9. tools/sim_figures.py and the campaign read it.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "model/types.hpp"

namespace stewart::sim {

class RunCsv {
 public:
  struct Row {
    double t_s = 0.0;              // scenario time
    model::Vec12 truth, estimate;  // pose then rates
    model::Vec6 ref_q, ref_qdot;
    model::Vec6 legs_true_m, legs_measured_m;
    model::Vec6 duty, force_n;
    const char* mode = "";
    std::uint32_t faults = 0;
    double e_t = 0.0, e_l = 0.0;
  };

  RunCsv() = default;
  ~RunCsv() { close(); }
  RunCsv(const RunCsv&) = delete;
  RunCsv& operator=(const RunCsv&) = delete;

  // Creates the file and writes its header; false (and nothing open) when it cannot.
  bool open(const std::string& path);
  bool is_open() const { return f_ != nullptr; }
  void write(const Row& row);  // nothing when not open
  void close();

 private:
  std::FILE* f_ = nullptr;
};

}  // namespace stewart::sim
