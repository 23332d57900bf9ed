// One instance of every controller of the table (controller_table.hpp), and the switch that
// calls the selected one. The firmware's slow step includes it; nothing on the station does.
//
// A new controller's header goes in the list of includes below.
#pragma once

#include "control/controller.hpp"
#include "control/controller_table.hpp"
#include "control/controllers/fl_lqr_controller.hpp"
#include "control/controllers/kinematic_controller.hpp"
#include "control/controllers/pid_controller.hpp"
#include "control/controllers/smc_controller.hpp"
#include "params/profile.hpp"

namespace stewart::control {

namespace detail {
// A controller may offer configure(const ControllerParams&) (new parameters, taken as they
// are set) and ready() (false while what they ask for is still being prepared: FL-LQR
// designing its gain). One that offers neither reads its parameters each step and is always
// ready.
template <class C>
auto configure(C& c, const ControllerParams& p, int) noexcept -> decltype(c.configure(p)) {
  c.configure(p);
}
template <class C>
void configure(C&, const ControllerParams&, long) noexcept {}
template <class C>
auto ready(const C& c, int) noexcept -> decltype(c.ready()) {
  return c.ready();
}
template <class C>
bool ready(const C&, long) noexcept {
  return true;
}
// A controller may offer linearised(const ControllerParams&, LinearLaw&) (its law near the
// reference, for the closed loop's model); one that does not has no model.
template <class C>
auto linearised(const C& c, const ControllerParams& p, LinearLaw& out, int) noexcept -> decltype(c.linearised(p, out)) {
  return c.linearised(p, out);
}
template <class C>
bool linearised(const C&, const ControllerParams&, LinearLaw&, long) noexcept {
  return false;
}
}  // namespace detail

// One instance of every controller, and the switch that calls the selected one (a switch,
// not pointers: the compiler sees every call and the slow step pays no indirection).
class ControllerBank {
 public:
  explicit ControllerBank(const params::Profile& p) noexcept
      : profile_(p)
#define STEWART_CONTROLLER_INIT(id, member, Class, name, about, param_list) , member##_(p)
            STEWART_CONTROLLERS(STEWART_CONTROLLER_INIT)
#undef STEWART_CONTROLLER_INIT
  {
  }

  // Every controller, selected or not, follows the platform while nothing is tracked, so
  // that whichever is selected next starts from where the platform is.
  void follow(const ControlInputs& in) noexcept {
#define STEWART_CONTROLLER_FOLLOW(id, member, Class, name, about, param_list) member##_.follow(in);
    STEWART_CONTROLLERS(STEWART_CONTROLLER_FOLLOW)
#undef STEWART_CONTROLLER_FOLLOW
  }
  // A new reference starts: every controller, for the same reason.
  void restart(const model::Vec12& state) noexcept {
#define STEWART_CONTROLLER_RESTART(id, member, Class, name, about, param_list) member##_.restart(state);
    STEWART_CONTROLLERS(STEWART_CONTROLLER_RESTART)
#undef STEWART_CONTROLLER_RESTART
  }
  // The parameter table's values, as they are set (and at boot, as they are loaded).
  void configure(const ControllerParams& p) noexcept {
#define STEWART_CONTROLLER_CONFIGURE(id, member, Class, name, about, param_list) detail::configure(member##_, p, 0);
    STEWART_CONTROLLERS(STEWART_CONTROLLER_CONFIGURE)
#undef STEWART_CONTROLLER_CONFIGURE
  }
  // Whether this one may track now (the firmware arms and selects only one that is).
  bool ready(ControllerId which) const noexcept {
    switch (which) {
#define STEWART_CONTROLLER_READY(id, member, Class, name, about, param_list) \
  case ControllerId::member: return detail::ready(member##_, 0);
      STEWART_CONTROLLERS(STEWART_CONTROLLER_READY)
#undef STEWART_CONTROLLER_READY
    }
    return false;
  }
  // Its law near the reference with these parameters (controller.hpp); false for one that
  // offers none, or whose parameters give none (a gain that cannot be designed).
  bool linearised(ControllerId which, const ControllerParams& p, LinearLaw& out) const noexcept {
    switch (which) {
#define STEWART_CONTROLLER_LINEARISED(id, member, Class, name, about, param_list) \
  case ControllerId::member: return detail::linearised(member##_, p, out, 0);
      STEWART_CONTROLLERS(STEWART_CONTROLLER_LINEARISED)
#undef STEWART_CONTROLLER_LINEARISED
    }
    return false;
  }
  // The selected one, tracking.
  void step(ControllerId which, const ControlInputs& in, ControlOutputs& out) noexcept {
    switch (which) {
#define STEWART_CONTROLLER_STEP(id, member, Class, name, about, param_list) \
  case ControllerId::member: member##_.step(in, out); break;
      STEWART_CONTROLLERS(STEWART_CONTROLLER_STEP)
#undef STEWART_CONTROLLER_STEP
    }
  }

#define STEWART_CONTROLLER_GET(id, member, Class, name, about, param_list) \
  const Class& member() const noexcept { return member##_; }
  STEWART_CONTROLLERS(STEWART_CONTROLLER_GET)
#undef STEWART_CONTROLLER_GET

  const params::Profile& profile() const noexcept { return profile_; }

 private:
  const params::Profile& profile_;  // what every controller was designed for
#define STEWART_CONTROLLER_MEMBER(id, member, Class, name, about, param_list) Class member##_;
  STEWART_CONTROLLERS(STEWART_CONTROLLER_MEMBER)
#undef STEWART_CONTROLLER_MEMBER
};

}  // namespace stewart::control
