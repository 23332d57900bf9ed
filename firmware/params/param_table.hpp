// The runtime parameters, declared once in kParamTable: what an operator may change over the
// link without a rebuild (each leg's calibration, the fast loop's kp, ki, filters, watchdog
// thresholds and soft limits, the EKF's noise figures, the link-loss timeout), and, listed
// read-only (kCompiledIn), the drive's duty limit and slew and the fast loop's kv, which
// stay compiled into its 1 kHz step (fastloop/config.hpp, Tuning).
// Each row gives the id on the link, the name, whether it is an integer, the unit, the
// closed range a set must fall in, and the supervisor modes in which a set is accepted;
// the default is what the compiled-in parameters (params::kFastLoop, the profile's
// Estimation, kLinkLossTimeoutMs) hold. docs/parameters.md is generated from this table
// (`make docs`), and a test fails when the committed page differs.
//
// Ranges are what the formats and the hardware allow for each value alone. Rules across
// values (retracted below extended, a span the calibration gain's format can hold, stall
// duty below the duty limit) are checked on the whole set (runtime/param_store.hpp).
#pragma once

#include <cstddef>
#include <cstdint>

#include "control/controller_table.hpp"
#include "estimation/estimator_table.hpp"
#include "model/frames.hpp"
#include "params/fastloop.hpp"
#include "params/profile.hpp"

namespace stewart::params {

// Link-loss failsafe (runtime/heartbeat.hpp): no valid heartbeat for this long while
// running makes the firmware hold, then ramp down and disarm.
inline constexpr int kLinkLossTimeoutMs = 500;
// Offboard control (runtime/offboard.hpp): a setpoint answers a telemetry frame no older than
// kOffboardMaxAgeMs, and none for kOffboardTimeoutMs brings the platform to a soft stop.
inline constexpr int kOffboardMaxAgeMs = 50;
inline constexpr int kOffboardTimeoutMs = 100;

// Everything a parameter can change, in the structs the firmware builds its parts from.
struct RuntimeParams {
  FastLoop fast;
  Estimation estimation;
  std::int32_t link_loss_timeout_ms;
  std::int32_t offboard_max_age_ms;
  std::int32_t offboard_timeout_ms;
  control::ControllerParams controllers;   // each controller's gains (params/controllers/)
  estimation::EstimatorParams estimators;  // each estimator's own (params/estimators/)
  model::FrameParams frames;               // the work and tool frames and the pivot (model/frames.hpp)
};

RuntimeParams default_runtime_params(const Profile& profile) noexcept;

enum class ParamType : std::uint8_t { integer = 0, real = 1 };

// Supervisor modes, as bits (the values of runtime::Mode).
inline constexpr std::uint8_t kInBoot = 1U << 0;
inline constexpr std::uint8_t kInInit = 1U << 1;
inline constexpr std::uint8_t kInIdle = 1U << 2;
inline constexpr std::uint8_t kInRun = 1U << 3;
inline constexpr std::uint8_t kInFault = 1U << 4;
inline constexpr std::uint8_t kInCalibrate = 1U << 5;
// Not moving: a calibration in progress moves the legs, and its result replaces the pots'.
inline constexpr std::uint8_t kNotRunning = kInBoot | kInInit | kInIdle | kInFault;
inline constexpr std::uint8_t kAnyMode = kNotRunning | kInRun | kInCalibrate;
// Listed and readable, but compiled in: a set is refused (read_only). The drive's duty limit
// and slew (the L298N's and the lead screw's) and kv (off by design; read at run time its
// test costs the tick more than its budget has room for, docs/zynq.md, make pil).
inline constexpr std::uint8_t kCompiledIn = 0;

struct ParamInfo {
  std::uint16_t id;
  const char* name;
  ParamType type;
  const char* unit;
  double min;
  double max;
  std::uint8_t modes;  // kIn* bits: where a set is accepted
  const char* meaning;
  double (*get)(const RuntimeParams&);
  void (*set)(RuntimeParams&, double);
};

inline constexpr std::size_t kParamNameMax = 31;  // longest name, without the NUL
inline constexpr std::size_t kParamUnitMax = 11;

extern const ParamInfo kParamTable[];
extern const std::size_t kParamCount;

// The table's rows counted at compile time, so that what is sized by them (the stored image,
// runtime/param_store.hpp) grows with a plug-in's parameters: the fixed rows, then every
// controller's and estimator's list. param_table.cpp checks the sum against the table.
inline constexpr std::size_t kFixedParamCount = 62;
#define STEWART_COUNT_PARAM(...) +1
#define STEWART_COUNT_PLUGIN_PARAMS(id, member, Class, name, about, param_list) param_list(STEWART_COUNT_PARAM)
inline constexpr std::size_t kParamRowCount =
    kFixedParamCount STEWART_CONTROLLERS(STEWART_COUNT_PLUGIN_PARAMS) STEWART_ESTIMATORS(STEWART_COUNT_PLUGIN_PARAMS);
#undef STEWART_COUNT_PLUGIN_PARAMS
#undef STEWART_COUNT_PARAM

// The row with this id, or nullptr.
const ParamInfo* find_param(std::uint16_t id) noexcept;
// The row with this name, or nullptr.
const ParamInfo* find_param(const char* name) noexcept;

}  // namespace stewart::params
