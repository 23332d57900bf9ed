#include "shared/control_arbiter.hpp"

namespace stewart::station {

void ControlArbiter::opened(std::uint64_t tab, const std::string& peer, std::int64_t now_ns, const char* kind,
                            std::uint64_t shown) {
  tabs_[tab] = Tab{peer, kind, shown != 0 ? shown : tab, now_ns};
}

bool ControlArbiter::closed(std::uint64_t tab) {
  tabs_.erase(tab);
  if (tab != controller_) return false;
  controller_ = 0;
  return true;
}

bool ControlArbiter::heard(std::uint64_t tab, std::int64_t now_ns) {
  const auto it = tabs_.find(tab);
  if (it == tabs_.end()) return false;
  it->second.last_seen_ns = now_ns;
  return true;
}

ControlArbiter::Take ControlArbiter::take(std::uint64_t tab, bool take_over, std::uint64_t& previous) {
  previous = controller_;
  if (controller_ != 0 && controller_ != tab && !take_over) return Take::kRefused;
  const bool from_another = controller_ != 0 && controller_ != tab;
  controller_ = tab;
  return from_another ? Take::kTakenOver : Take::kTaken;
}

bool ControlArbiter::release(std::uint64_t tab) {
  if (tab == 0 || tab != controller_) return false;
  controller_ = 0;
  return true;
}

bool ControlArbiter::drop_silent(std::int64_t now_ns, std::int64_t limit_ms, std::uint64_t& dropped,
                                 std::int64_t& silent_ms) {
  if (controller_ == 0) return false;
  const auto it = tabs_.find(controller_);
  if (it == tabs_.end()) return false;
  const std::int64_t silent = (now_ns - it->second.last_seen_ns) / 1000000;
  if (silent <= limit_ms) return false;
  dropped = controller_;
  silent_ms = silent;
  controller_ = 0;
  return true;
}

std::string ControlArbiter::who(std::uint64_t tab) const {
  const auto it = tabs_.find(tab);
  if (it == tabs_.end()) return "party " + std::to_string(tab);
  return it->second.kind + " " + std::to_string(it->second.shown) + " (" + it->second.peer + ")";
}

std::string ControlArbiter::peer(std::uint64_t tab) const {
  const auto it = tabs_.find(tab);
  return it == tabs_.end() ? std::string() : it->second.peer;
}

}  // namespace stewart::station
