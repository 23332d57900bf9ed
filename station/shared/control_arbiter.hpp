// Which program is in control of the platform that `stewartctl serve` shares: a browser tab
// (hmi_bridge.hpp) or a program on the shared session (shared_link.hpp), at most one; another
// takes control only when it asks to take it over; one that closes, or that stays silent too
// long while the platform moves, loses it. It knows the parties and the time; what losing
// control does to the platform (a disarm) is theirs who serve them.
#pragma once

#include <cstdint>
#include <map>
#include <string>

namespace stewart::station {

class ControlArbiter {
 public:
  enum class Take {
    kTaken,      // no tab was in control, or this one already was
    kTakenOver,  // from another tab, which the asking operator confirmed
    kRefused,    // another tab is in control and the ask was not to take it over
  };

  // A party opened (peer: its address, kind: "tab" or "client", for the operator's messages)
  // or closed. closed() says whether it was in control: no one is now. Ids are the caller's,
  // unique across kinds.
  // `shown`: its number in messages (0: the id itself).
  void opened(std::uint64_t tab, const std::string& peer, std::int64_t now_ns, const char* kind = "tab",
              std::uint64_t shown = 0);
  bool closed(std::uint64_t tab);
  // The tab spoke (any message): it is alive. False for a tab that is not open.
  bool heard(std::uint64_t tab, std::int64_t now_ns);

  // take_over: the operator confirmed taking control from the tab that has it.
  // previous: the tab in control before (0 for none).
  Take take(std::uint64_t tab, bool take_over, std::uint64_t& previous);
  // False when the tab was not in control (nothing changes).
  bool release(std::uint64_t tab);

  // The tab in control has been silent more than limit_ms: it loses control, and silent_ms
  // says for how long. False (nothing changes) otherwise, or when no tab is in control.
  bool drop_silent(std::int64_t now_ns, std::int64_t limit_ms, std::uint64_t& dropped, std::int64_t& silent_ms);

  std::uint64_t controller() const { return controller_; }
  bool in_control(std::uint64_t tab) const { return tab != 0 && tab == controller_; }
  bool is_open(std::uint64_t tab) const { return tabs_.count(tab) != 0; }
  std::size_t tabs() const { return tabs_.size(); }
  // "tab N (peer)", "client N (peer)", or "party N" for one that has closed.
  std::string who(std::uint64_t tab) const;
  std::string peer(std::uint64_t tab) const;

 private:
  struct Tab {
    std::string peer;
    std::string kind;
    std::uint64_t shown = 0;
    std::int64_t last_seen_ns = 0;
  };
  std::map<std::uint64_t, Tab> tabs_;
  std::uint64_t controller_ = 0;
};

}  // namespace stewart::station
