// A tab's request, checked whole before the bridge acts on it: a JSON object with an "op"
// the bridge knows, an optional numeric "id" the answer carries back, and each op's fields
// of the right type and range. Anything else is refused with a sentence that says what is
// wrong, and nothing is sent to the platform.
#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "control/controller_table.hpp"
#include "estimation/estimator_table.hpp"
#include "control/reference.hpp"
#include "model/types.hpp"
#include "motion/sea_state.hpp"
#include "protocol/link_messages.hpp"

namespace stewart::hmi {

enum class Op {
  alive,         // the page is there (the in-control tab's own heartbeat)
  take_control,  // force: take it from another tab
  release_control,
  arm,     // confirmed must be true
  disarm,  // from any tab, in control or not
  hold,
  clear,
  go_to,            // pose (SI), duration_s
  check_pose,       // pose: the firmware's check and the legs, nothing sent
  user_pose,        // pose of the platform: the same pose in the user's frames (docs/frames.md)
  workspace_slice,  // pose, axes [a, b], half [a, b]: a slice of the workspace through it
  run,              // scenario
  motion_plan,      // source (earthquake, sea, vehicle) and its fields: a trajectory fitted, nothing sent
  stream,           // name, csv, smoothing
  stop_stream,
  select_controller,  // controller
  select_estimator,   // estimator
  calibrate,          // confirmed must be true; applied, not saved, until calibrate_save
  calibrate_save,
  calibrate_discard,
  param_list,
  param_set,  // name, value
  param_save,
  param_reset,  // name, or all
  param_backup,
  param_restore,  // backup (object), save
  record_start,
  record_stop,
  recordings,
  replay,  // file, speed
  replay_stop,
};

const char* to_string(Op op);
// True for what a tab may do without being in control: watching, reading, and stopping.
bool needs_control(Op op);

struct Request {
  Op op = Op::alive;
  double id = 0;  // echoed in the answer (0 when none was given)
  bool confirmed = false, force = false, all = false, save = false;
  model::Vec6 pose = model::Vec6::Zero();
  double duration_s = 0, smoothing = 0, value = 0, speed = 1;
  control::Scenario scenario = control::Scenario::hold;
  control::ControllerId controller = control::ControllerId::fl_lqr;
  estimation::EstimatorId estimator = estimation::EstimatorId::ekf;
  std::string name, csv, file;
  nlohmann::ordered_json backup, washout = nlohmann::ordered_json::object();
  // motion_plan: the source; an earthquake's csv, axis (0..2) and units; a sea's Hs, Tp,
  // spectrum, heading, duration_s and seed; a vehicle's csv and washout parameters
  // ({name: number}, judged by the fit: motion::washout_from_json).
  std::string source, units = "g";
  motion::WaveSpectrum spectrum = motion::WaveSpectrum::jonswap;
  int axis = 0;
  double hs_m = 1.0, tp_s = 7.0, heading_deg = 45.0;
  std::uint64_t seed = 1;
  int axes[2] = {0, 1};           // workspace_slice: pose axes 0..5
  double half[2] = {0.25, 0.25};  // and the half-widths along them (m or rad)
};
// A slice's cells per side in the HMI: fine enough to see the joints' curves, small enough to
// answer within a frame or two (61 x 61 checks take a few milliseconds).
inline constexpr int kHmiSliceCells = 61;

inline constexpr std::size_t kMaxCsvBytes = 2u << 20;
inline constexpr double kMaxGotoS = 600.0;

// False with `error` (a sentence for the operator) when `text` is not a request we take.
bool parse_request(const std::string& text, Request& out, std::string& error);

// A recording's file name as the page may give it: letters, digits, '-', '_', '.', ending in
// ".mcap", no path.
bool recording_name_ok(const std::string& name);

}  // namespace stewart::hmi
