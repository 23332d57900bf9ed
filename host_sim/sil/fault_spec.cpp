#include "sil/fault_spec.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "cli/parse_number.hpp"
#include "params/fastloop.hpp"
#include "runtime/faults.hpp"

namespace stewart::sim {
namespace {

struct KindInfo {
  FaultKind kind;
  const char* name;
  bool has_channel;
};

constexpr KindInfo kKinds[] = {
    {FaultKind::imu_dropout, "imu_dropout", false},
    {FaultKind::imu_corrupt, "imu_corrupt", false},
    {FaultKind::adc_spike, "adc_spike", true},
    {FaultKind::open_pot, "open_pot", true},
    {FaultKind::stall, "stall", true},
    {FaultKind::slow_overrun, "slow_overrun", false},
    {FaultKind::link_garbage, "link_garbage", false},
};

}  // namespace

const char* to_string(FaultKind k) {
  for (const KindInfo& i : kKinds) {
    if (i.kind == k) return i.name;
  }
  return "unknown";
}

bool parse_fault_spec(const std::string& spec, std::vector<FaultEvent>& out, std::string& error) {
  std::vector<FaultEvent> events;
  std::size_t pos = 0;
  while (pos <= spec.size()) {
    const std::size_t comma = spec.find(',', pos);
    const std::string ev = spec.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    pos = comma == std::string::npos ? spec.size() + 1 : comma + 1;
    const std::size_t at = ev.find('@');
    if (at == std::string::npos) {
      error = "fault '" + ev + "': expected KIND[:CHANNEL]@START[+DURATION]";
      return false;
    }
    std::string head = ev.substr(0, at);
    std::string when = ev.substr(at + 1);
    int channel = -1;
    const std::size_t colon = head.find(':');
    if (colon != std::string::npos) {
      double ch = 0;
      if (!apps::parse_number(head.substr(colon + 1), ch) || ch < 0 || ch > 5 || ch != std::floor(ch)) {
        error = "fault '" + ev + "': the channel must be 0..5";
        return false;
      }
      channel = static_cast<int>(ch);
      head = head.substr(0, colon);
    }
    const KindInfo* kind = nullptr;
    for (const KindInfo& i : kKinds) {
      if (head == i.name) kind = &i;
    }
    if (kind == nullptr) {
      error = "fault '" + ev + "': unknown kind '" + head +
              "' (imu_dropout, imu_corrupt, adc_spike, open_pot, stall, slow_overrun, link_garbage)";
      return false;
    }
    if (kind->has_channel != (channel >= 0)) {
      error = "fault '" + ev + (kind->has_channel ? "': needs a channel, KIND:CH" : "': takes no channel");
      return false;
    }
    double start = 0, duration = -1;
    const std::size_t plus = when.find('+');
    if (!apps::parse_number(when.substr(0, plus), start) || start < 0 ||
        (plus != std::string::npos && (!apps::parse_number(when.substr(plus + 1), duration) || duration <= 0))) {
      error = "fault '" + ev + "': START and DURATION must be non-negative seconds";
      return false;
    }
    events.push_back(FaultEvent{kind->kind, channel, start, duration});
  }
  out = events;
  return true;
}

int expected_fault_bit(const FaultEvent& e) {
  switch (e.kind) {
    case FaultKind::imu_dropout: return runtime::kFaultImuTimeout;
    case FaultKind::open_pot: return static_cast<int>(runtime::kFaultPotOpen0) + e.channel;
    case FaultKind::stall: return static_cast<int>(runtime::kFaultTracking0) + e.channel;
    case FaultKind::slow_overrun: return runtime::kFaultSlowOverrun;
    default: return -1;
  }
}

double stall_due_error_m() { return params::kFastLoop.stall_duty / params::kFastLoop.kp_duty_per_m; }

double detection_deadline_s(const FaultEvent& e, double due_after_s) {
  const params::FastLoop& f = params::kFastLoop;
  double threshold = -1.0;
  switch (e.kind) {
    case FaultKind::open_pot: threshold = f.open_pot_ticks * 1e-3; break;
    case FaultKind::imu_dropout: threshold = f.imu_timeout_ticks * 1e-3; break;
    case FaultKind::slow_overrun: threshold = (f.slow_overruns_to_fault + 1) * f.ticks_per_slow_step * 1e-3; break;
    case FaultKind::stall: threshold = f.tracking_error_ticks * 1e-3 + kStallCommandLag_s; break;
    default: return -1.0;
  }
  if (due_after_s < 0.0) return -1.0;
  const double deadline = due_after_s + threshold + kDetectionMargin_s;
  if (e.duration_s >= 0.0 && e.duration_s < deadline) return -1.0;
  return deadline;
}

std::uint32_t allowed_fault_bits(const FaultEvent& e) {
  const int bit = expected_fault_bit(e);
  std::uint32_t bits = bit >= 0 ? (1U << bit) : 0U;
  if (e.kind == FaultKind::slow_overrun) {
    bits |= runtime::fault_mask(runtime::kFaultImuTimeout) | runtime::fault_mask(runtime::kFaultStaleSetpoint);
  }
  if (e.kind == FaultKind::imu_corrupt) bits |= runtime::fault_mask(runtime::kFaultImuTimeout);
  return bits;
}

FaultJudgment judge_faults(const std::vector<FaultEvent>& injected, const std::vector<double>& detected_after_s,
                           const std::vector<double>& due_after_s, std::uint32_t first_faults,
                           std::uint32_t faults_seen) {
  FaultJudgment j;
  std::uint32_t allowed = 0;
  for (std::size_t i = 0; i < injected.size(); ++i) {
    const FaultEvent& e = injected[i];
    allowed |= allowed_fault_bits(e);
    EventJudgment ev{};
    ev.expected_bit = expected_fault_bit(e);
    ev.deadline_s = detection_deadline_s(e, i < due_after_s.size() ? due_after_s[i] : 0.0);
    ev.detected_after_s = i < detected_after_s.size() ? detected_after_s[i] : -1.0;
    ev.first = ev.expected_bit >= 0 && first_faults == (1U << ev.expected_bit);
    j.events.push_back(ev);
  }
  j.unexpected_bits = faults_seen & ~allowed;
  return j;
}

}  // namespace stewart::sim
