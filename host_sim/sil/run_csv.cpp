#include "sil/run_csv.hpp"

namespace stewart::sim {

bool RunCsv::open(const std::string& path) {
  close();
  f_ = std::fopen(path.c_str(), "w");
  if (f_ == nullptr) return false;
  std::fprintf(f_, "t");
  const char* axes[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  for (const char* prefix : {"true_", "est_", "ref_"}) {
    for (const char* a : axes) std::fprintf(f_, ",%s%s", prefix, a);
    for (const char* a : axes) std::fprintf(f_, ",%s%s_rate", prefix, a);
  }
  for (int i = 0; i < 6; ++i) std::fprintf(f_, ",leg%d_true", i);
  for (int i = 0; i < 6; ++i) std::fprintf(f_, ",leg%d_meas", i);
  for (int i = 0; i < 6; ++i) std::fprintf(f_, ",duty%d", i);
  for (int i = 0; i < 6; ++i) std::fprintf(f_, ",force%d", i);
  std::fprintf(f_, ",mode,faults,e_t,e_l\n");
  return true;
}

void RunCsv::write(const Row& row) {
  if (f_ == nullptr) return;
  std::fprintf(f_, "%.3f", row.t_s);
  for (int i = 0; i < 12; ++i) std::fprintf(f_, ",%.7g", row.truth(i));
  for (int i = 0; i < 12; ++i) std::fprintf(f_, ",%.7g", row.estimate(i));
  for (int i = 0; i < 6; ++i) std::fprintf(f_, ",%.7g", row.ref_q(i));
  for (int i = 0; i < 6; ++i) std::fprintf(f_, ",%.7g", row.ref_qdot(i));
  for (int i = 0; i < 6; ++i) std::fprintf(f_, ",%.7g", row.legs_true_m(i));
  for (int i = 0; i < 6; ++i) std::fprintf(f_, ",%.7g", row.legs_measured_m(i));
  for (int i = 0; i < 6; ++i) std::fprintf(f_, ",%.5g", row.duty(i));
  for (int i = 0; i < 6; ++i) std::fprintf(f_, ",%.5g", row.force_n(i));
  std::fprintf(f_, ",%s,%u,%.6g,%.6g\n", row.mode, row.faults, row.e_t, row.e_l);
}

void RunCsv::close() {
  if (f_ != nullptr) std::fclose(f_);
  f_ = nullptr;
}

}  // namespace stewart::sim
