// Every controller the firmware can run, declared once. The link's controller id, the names
// stewartctl, the HMI, the simulator and the campaigns take, telemetry's name and
// docs/controllers.md all come from this list; nothing else keeps one.
//
// To add a controller: its class (controller.hpp says what it must offer) in
// control/controllers/, its header below, and one line in the list with the next free id.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "control/controller.hpp"
#include "control/controllers/fl_lqr_controller.hpp"
#include "control/controllers/kinematic_controller.hpp"
#include "params/profile.hpp"

// X(id, member, Class, "name", "what it is, in a line")
#define STEWART_CONTROLLERS(X)                                                                       \
  X(0, fl_lqr, FlLqrController, "fl-lqr",                                                            \
    "feedback linearisation on the platform's dynamic model with an LQR on the error (the paper's)") \
  X(1, kinematic, KinematicController, "kinematic",                                                  \
    "the reference's inverse kinematics one period ahead, rate-limited: no model, no force feed-forward")

namespace stewart::control {

enum class ControllerId : std::uint8_t {
#define STEWART_CONTROLLER_ENUM(id, member, Class, name, about) member = id,
  STEWART_CONTROLLERS(STEWART_CONTROLLER_ENUM)
#undef STEWART_CONTROLLER_ENUM
};

struct ControllerInfo {
  ControllerId id;
  const char* name;
  const char* about;
};

inline constexpr ControllerInfo kControllerTable[] = {
#define STEWART_CONTROLLER_INFO(id, member, Class, name, about) {ControllerId::member, name, about},
    STEWART_CONTROLLERS(STEWART_CONTROLLER_INFO)
#undef STEWART_CONTROLLER_INFO
};
inline constexpr std::size_t kControllerCount = sizeof kControllerTable / sizeof kControllerTable[0];

// The table's ids are 0 .. kControllerCount - 1, in order: an id is its row.
constexpr bool controller_ids_are_rows() {
  for (std::size_t i = 0; i < kControllerCount; ++i) {
    if (static_cast<std::size_t>(kControllerTable[i].id) != i) return false;
  }
  return true;
}
static_assert(controller_ids_are_rows(), "controller ids must be 0, 1, 2, ... in the order of the list");

// Whether a link's byte names a controller.
constexpr bool is_controller(std::uint8_t id) { return id < kControllerCount; }
// Its row; nullptr for an id no controller has.
constexpr const ControllerInfo* controller_info(std::uint8_t id) {
  return is_controller(id) ? &kControllerTable[id] : nullptr;
}
inline const char* controller_name(ControllerId id) { return kControllerTable[static_cast<std::size_t>(id)].name; }
// The controller of this name; false if there is none.
inline bool parse_controller(const char* name, ControllerId& out) {
  for (const ControllerInfo& c : kControllerTable) {
    if (name != nullptr && std::strcmp(name, c.name) == 0) {
      out = c.id;
      return true;
    }
  }
  return false;
}

// One instance of every controller, and the switch that calls the selected one (a switch,
// not pointers: the compiler sees every call and the slow step pays no indirection).
class ControllerBank {
 public:
  explicit ControllerBank(const params::Profile& p) noexcept
      : profile_(p)
#define STEWART_CONTROLLER_INIT(id, member, Class, name, about) , member##_(p)
            STEWART_CONTROLLERS(STEWART_CONTROLLER_INIT)
#undef STEWART_CONTROLLER_INIT
  {
  }

  // Every controller, selected or not, follows the platform while nothing is tracked, so
  // that whichever is selected next starts from where the platform is.
  void follow(const ControlInputs& in) noexcept {
#define STEWART_CONTROLLER_FOLLOW(id, member, Class, name, about) member##_.follow(in);
    STEWART_CONTROLLERS(STEWART_CONTROLLER_FOLLOW)
#undef STEWART_CONTROLLER_FOLLOW
  }
  // A new reference starts: every controller, for the same reason.
  void restart(const model::Vec12& state) noexcept {
#define STEWART_CONTROLLER_RESTART(id, member, Class, name, about) member##_.restart(state);
    STEWART_CONTROLLERS(STEWART_CONTROLLER_RESTART)
#undef STEWART_CONTROLLER_RESTART
  }
  // The selected one, tracking.
  void step(ControllerId which, const ControlInputs& in, ControlOutputs& out) noexcept {
    switch (which) {
#define STEWART_CONTROLLER_STEP(id, member, Class, name, about) \
  case ControllerId::member: member##_.step(in, out); break;
      STEWART_CONTROLLERS(STEWART_CONTROLLER_STEP)
#undef STEWART_CONTROLLER_STEP
    }
  }

#define STEWART_CONTROLLER_GET(id, member, Class, name, about) \
  const Class& member() const noexcept { return member##_; }
  STEWART_CONTROLLERS(STEWART_CONTROLLER_GET)
#undef STEWART_CONTROLLER_GET

  const params::Profile& profile() const noexcept { return profile_; }

 private:
  const params::Profile& profile_;  // what every controller was designed for
#define STEWART_CONTROLLER_MEMBER(id, member, Class, name, about) Class member##_;
  STEWART_CONTROLLERS(STEWART_CONTROLLER_MEMBER)
#undef STEWART_CONTROLLER_MEMBER
};

}  // namespace stewart::control
