// Processor in the loop: the cross-compiled zynq-pil image in QEMU against the ODE plant.
// Run by the zynq-pil build's ctest, which names the image in STEWART_PIL_IMAGE (the host
// build that compiles this has no image of its own).
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "sil/sil_run.hpp"

namespace stewart::sim {
namespace {

// The budgets of the issue (docs/zynq.md: measured 1,860 and 135,210 over the 60 s step). Under
// icount the counts are deterministic, so a run over a budget is a regression, not noise.
constexpr long long kSlowStepBudget_insns = 150000;
constexpr long long kFastTickBudget_insns = 2000;

std::string image() {
  const char* p = std::getenv("STEWART_PIL_IMAGE");
  return p != nullptr ? p : "";
}

SilConfig step(double seconds) {
  SilConfig c;
  c.scenario = control::Scenario::step;
  c.duration_s = seconds;
  return c;
}

// 6 s of the step in SIL and with `image` in the loop; false (with the reason reported) if
// either did not complete. Checks what every PIL target must match.
bool step_like_sil(const std::string& image, SilResult& pil) {
  SilConfig c = step(6.0);
  const SilResult sil = run_sil(c);
  EXPECT_TRUE(sil.ok) << sil.error;
  c.pil_image = image;
  pil = run_sil(c);
  EXPECT_TRUE(pil.ok) << pil.error;
  if (!sil.ok || !pil.ok) return false;
  EXPECT_EQ(pil.final_mode, "run");
  EXPECT_EQ(pil.faults_seen, 0U);
  // The first step has converged by 6 s: SIL gives 0.0053.
  EXPECT_LT(pil.e_t_final, 0.01);
  // Both CPUs do the same IEEE-754 double operations in the same order (no fused
  // multiply-add on the Cortex-A9's VFPv3, none emitted on x86-64 without -march; the
  // myRIO's soft-float calling convention changes nothing there), and the fast loop is
  // integer: the duties, so the plant's whole trajectory, are the same bits.
  EXPECT_EQ(pil.e_t_final, sil.e_t_final);
  EXPECT_EQ(pil.e_t_rms, sil.e_t_rms);
  // The estimate comes back as telemetry floats: e_l agrees to float precision.
  EXPECT_NEAR(pil.e_l_final, sil.e_l_final, 1e-6 * sil.e_l_final + 1e-9);
  return true;
}

TEST(PilSmoke, StepTracksBitForBitLikeSilWithinTheInstructionBudgets) {
  ASSERT_FALSE(image().empty()) << "STEWART_PIL_IMAGE is not set (ctest of the zynq-pil build sets it)";
  SilResult pil;
  ASSERT_TRUE(step_like_sil(image(), pil));
  EXPECT_EQ(pil.deadline_overruns, 0U);
  EXPECT_GT(pil.fast_tick_insns_max, 0);
  EXPECT_LE(pil.fast_tick_insns_max, kFastTickBudget_insns);
  EXPECT_GT(pil.slow_step_insns_max, 0);
  EXPECT_LE(pil.slow_step_insns_max, kSlowStepBudget_insns);
  std::printf("pil: fast_tick_insns_max %lld slow_step_insns_max %lld rtf %.2f\n", pil.fast_tick_insns_max,
              pil.slow_step_insns_max, pil.rtf);
}

// The myRIO binary (ARMv7, soft-float ABI, glibc) under qemu-arm in its --pil mode, over UDP.
// Run by the myrio build's ctest, which names it in STEWART_MYRIO_BINARY.
TEST(MyRioPil, StepTracksBitForBitLikeSil) {
  const char* binary = std::getenv("STEWART_MYRIO_BINARY");
  ASSERT_NE(binary, nullptr) << "STEWART_MYRIO_BINARY is not set (ctest of the myrio build sets it)";
  SilResult pil;
  ASSERT_TRUE(step_like_sil(binary, pil));
  EXPECT_EQ(pil.fast_tick_insns_max, -1) << "qemu-arm counts no instructions";
  std::printf("myrio pil: rtf %.2f\n", pil.rtf);
}

TEST(PilSmoke, MissingImageIsAClearError) {
  SilConfig c = step(1.0);
  c.pil_image = "/nonexistent/stewart_fw_pil.elf";
  const SilResult r = run_sil(c);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("/nonexistent/stewart_fw_pil.elf"), std::string::npos) << r.error;
}

TEST(PilSmoke, AnImageThatNeverAnswersTimesOutWithTheReason) {
  // The bare-metal Zynq image boots, but speaks no PIL: the runner must give up, not hang.
  const char* other = std::getenv("STEWART_ZYNQ_IMAGE");
  if (other == nullptr) GTEST_SKIP() << "STEWART_ZYNQ_IMAGE not set";
  SilConfig c = step(1.0);
  c.pil_image = other;
  const SilResult r = run_sil(c);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("within 10 s"), std::string::npos) << r.error;
}

}  // namespace
}  // namespace stewart::sim
