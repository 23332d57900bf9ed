// Every controller the firmware can run, declared once. The link's controller id, the names
// stewartctl, the HMI, the simulator and the campaigns take, telemetry's name, each
// controller's parameters (their rows in the parameter table) and docs/controllers.md all
// come from this list; nothing else keeps one.
//
// Light on purpose (no Eigen, no controller code): the station's programs and the parameter
// table include it. The controllers themselves are in control/controller_bank.hpp.
//
// To add a controller: its class (controller.hpp says what it must offer) in
// control/controllers/ and its header in controller_bank.hpp; its parameters, if it has
// any, in params/controllers/ and that header below; one line in the list with the next
// free id. docs/controllers.md walks through it.
#pragma once

#include <cstddef>
#include <cstdint>

#include "params/controllers/fl_lqr.hpp"
#include "params/controllers/pid.hpp"
#include "params/controllers/smc.hpp"
#include "params/plugin_rows.hpp"

// X(id, member, Class, "name", "what it is, in a line", PARAMS)
// PARAMS is the controller's list of parameters (params/controllers/), or STEWART_NO_PARAMS.
#define STEWART_CONTROLLERS(X)                                                                             \
  X(0, fl_lqr, FlLqrController, "fl-lqr",                                                                  \
    "feedback linearisation on the platform's dynamic model with an LQR on the error (the paper's)",       \
    STEWART_FL_LQR_PARAMS)                                                                                 \
  X(1, kinematic, KinematicController, "kinematic",                                                        \
    "the reference's inverse kinematics one period ahead, rate-limited: no model, no force feed-forward",  \
    STEWART_NO_PARAMS)                                                                                     \
  X(2, pid, PidController, "pid",                                                                          \
    "PID on the pose error in task space, with the model's gravity as the only force feed-forward",        \
    STEWART_PID_PARAMS)                                                                                    \
  X(3, smc, SmcController, "smc",                                                                          \
    "sliding mode on the model's inverse dynamics, with a boundary layer: robust to what the model lacks", \
    STEWART_SMC_PARAMS)

namespace stewart::control {

enum class ControllerId : std::uint8_t {
#define STEWART_CONTROLLER_ENUM(id, member, Class, name, about, param_list) member = id,
  STEWART_CONTROLLERS(STEWART_CONTROLLER_ENUM)
#undef STEWART_CONTROLLER_ENUM
};

struct ControllerInfo {
  ControllerId id;
  const char* name;
  const char* about;
};

inline constexpr ControllerInfo kControllerTable[] = {
#define STEWART_CONTROLLER_INFO(id, member, Class, name, about, param_list) {ControllerId::member, name, about},
    STEWART_CONTROLLERS(STEWART_CONTROLLER_INFO)
#undef STEWART_CONTROLLER_INFO
};
inline constexpr std::size_t kControllerCount = sizeof kControllerTable / sizeof kControllerTable[0];

static_assert(params::ids_are_rows(kControllerTable), "controller ids must be 0, 1, 2, ... in the order of the list");

// Whether a link's byte names a controller.
constexpr bool is_controller(std::uint8_t id) { return id < kControllerCount; }
// Its row; nullptr for an id no controller has.
constexpr const ControllerInfo* controller_info(std::uint8_t id) {
  return is_controller(id) ? &kControllerTable[id] : nullptr;
}
inline const char* controller_name(ControllerId id) { return kControllerTable[static_cast<std::size_t>(id)].name; }
// The controller of this name; false if there is none.
inline bool parse_controller(const char* name, ControllerId& out) {
  const ControllerInfo* c = params::row_named(kControllerTable, name);
  if (c != nullptr) out = c->id;
  return c != nullptr;
}

// Every controller's parameters, each controller's under its member name
// (params.pid.kp_translation), with the defaults of its list. A controller reads its own
// from ControlInputs::params; the parameter table sets and persists them.
struct ControllerParams {
#define STEWART_CONTROLLER_PARAM_GROUP(id, member, Class, name, about, param_list) \
  struct {                                                                         \
    param_list(STEWART_PLUGIN_PARAM_FIELD)                                         \
  } member;
  STEWART_CONTROLLERS(STEWART_CONTROLLER_PARAM_GROUP)
#undef STEWART_CONTROLLER_PARAM_GROUP
};

// A controller parameter's link id: its controller's block, the row's index within it.
constexpr std::uint16_t controller_param_id(ControllerId c, int index) {
  return params::plugin_param_id(params::kControllerParamBase, static_cast<int>(c), index);
}
static_assert(params::kControllerParamBase + params::kPluginParamStride * kControllerCount <=
                  params::kEstimatorParamBase,
              "the controllers' parameter ids reach the estimators'");
#define STEWART_CONTROLLER_PARAM_CHECKS(id, member, Class, name, about, param_list) \
  param_list(STEWART_PLUGIN_PARAM_CHECK)
STEWART_CONTROLLERS(STEWART_CONTROLLER_PARAM_CHECKS)
#undef STEWART_CONTROLLER_PARAM_CHECKS

}  // namespace stewart::control
