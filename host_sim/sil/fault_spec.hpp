// Faults injected into a SIL run, from a --faults spec:
//   SPEC  := EVENT (',' EVENT)*
//   EVENT := KIND [':' CHANNEL] '@' START_S ['+' DURATION_S]
// KIND and what it does to the plant or devices:
//   imu_dropout      no IMU frames                       -> imu_timeout
//   imu_corrupt      a byte of every IMU frame flipped   -> imu_crc_errors (imu_timeout if long)
//   adc_spike:CH     channel CH reads random codes       -> counted, gated (not a fault)
//   open_pot:CH      channel CH reads 0                  -> pot_open_CH
//   stall:CH         actuator CH jammed                  -> tracking_CH (once asked to move)
//   slow_overrun     the background does not run         -> slow_overrun
//   link_garbage     random bytes on the link            -> link counters (not a fault)
// Times are seconds of scenario time (after boot); no duration means to the end of the run.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace stewart::sim {

enum class FaultKind { imu_dropout, imu_corrupt, adc_spike, open_pot, stall, slow_overrun, link_garbage };

struct FaultEvent {
  FaultKind kind;
  int channel;  // -1 when the kind has none
  double start_s;
  double duration_s;  // < 0: to the end
  bool active(double t_s) const { return t_s >= start_s && (duration_s < 0.0 || t_s < start_s + duration_s); }
};

const char* to_string(FaultKind k);

// Parses a spec; false with a message naming the offending event on error.
bool parse_fault_spec(const std::string& spec, std::vector<FaultEvent>& out, std::string& error);

// The firmware fault bit an injected fault must raise, or -1 for the kinds that are only
// counted.
int expected_fault_bit(const FaultEvent& e);

// How long after its start an injected fault must be detected (its own threshold plus
// kDetectionMargin_s), or a negative value when the kind is only counted or the event is
// too short to reach its threshold. stewart_soak and the campaigns judge by it.
// `due_after_s`: how long after its start the fault became detectable at all. Only a stall
// waits for that: a jammed leg is told from a self-locked one at rest only once it is asked
// to move (stall_due_error_m below); the others are due at once (0). Negative: never due,
// so not judged.
inline constexpr double kDetectionMargin_s = 0.020;
double detection_deadline_s(const FaultEvent& e, double due_after_s = 0.0);
// A stall is due once the scenario's reference takes its leg this far from where it jammed:
// the error at which the fast loop's kp pushes with stall_duty (2 mm). From then the fast
// loop's stall test needs tracking_error_ticks (0.2 s), and the slow loop up to
// kStallCommandLag_s to bring its leg target there (its command leads the estimate by at
// most 5 mm and follows the reference within a few slow steps).
double stall_due_error_m();
inline constexpr double kStallCommandLag_s = 0.1;

// The fault bits an injected event may raise: its own and those it brings after it (a
// stuck background stops reading the IMU as well).
std::uint32_t allowed_fault_bits(const FaultEvent& e);

// A run's faults judged against what was injected, once, for stewart_soak and the summary
// that the campaigns read: per event, the fault it must raise, by when, when it was raised
// and whether it was the first; and the faults no event explains.
struct EventJudgment {
  int expected_bit;         // -1: the kind is only counted
  double deadline_s;        // < 0: no deadline (detection_deadline_s)
  double detected_after_s;  // < 0: not raised
  bool first;               // the run's first fault was this one alone
  bool judged() const { return expected_bit >= 0 && deadline_s > 0.0; }
  bool on_time() const { return detected_after_s >= 0.0 && detected_after_s <= deadline_s; }
};
struct FaultJudgment {
  std::vector<EventJudgment> events;  // in the order injected
  std::uint32_t unexpected_bits = 0;
};
// due_after_s: per event as detection_deadline_s takes it (missing entries: due at once).
FaultJudgment judge_faults(const std::vector<FaultEvent>& injected, const std::vector<double>& detected_after_s,
                           const std::vector<double>& due_after_s, std::uint32_t first_faults,
                           std::uint32_t faults_seen);

}  // namespace stewart::sim
