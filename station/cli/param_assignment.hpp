// NAME=VALUE on a command line (stewart_sim --set, stewart_model loop --set): a parameter of
// the table (docs/parameters.md) set in a parameter store as the firmware sets it in IDLE,
// so that what the firmware would refuse is refused before anything runs, in its words.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "cli/parse_number.hpp"
#include "model/frames.hpp"
#include "params/param_table.hpp"
#include "protocol/link_messages.hpp"
#include "runtime/param_store.hpp"

namespace stewart::apps {

struct ParamAssignment {
  std::uint16_t id;
  std::string name;
  double value;
};

// Parses `arg` and sets it in `store` (which keeps the ones before it: the rules across
// values see them together). False with `error` in words, the store unchanged.
inline bool assign_param(runtime::ParamStore& store, const std::string& arg, ParamAssignment& out, std::string& error) {
  const std::size_t eq = arg.find('=');
  const std::string name = arg.substr(0, eq);
  const params::ParamInfo* row = params::find_param(name.c_str());
  if (eq == std::string::npos || row == nullptr) {
    error = "--set wants NAME=VALUE with a parameter's name (docs/parameters.md), got '" + arg + "'";
    return false;
  }
  double value = 0.0;
  if (!parse_number(arg.substr(eq + 1), value)) {
    error = "--set " + name + ": not a number";
    return false;
  }
  const protocol::NackReason r = store.set(row->id, value, params::kInIdle);
  if (r != protocol::NackReason::none) {
    error = "--set " + arg + ": refused, " + protocol::to_string(r) + " (" + protocol::meaning(r) + ")";
    return false;
  }
  out = ParamAssignment{row->id, row->name, value};
  return true;
}

// The user's frames after NAME=VALUE sets of their parameters (work_*, tool_*, pivot_*: docs/
// frames.md), each judged as the firmware judges it in IDLE: for the tools that answer in
// the user's frames with no platform to read them from. False with `error` for another
// parameter or a refused value.
inline bool frames_from_sets(const params::Profile& p, const std::vector<std::string>& sets, model::FrameParams& out,
                             std::string& error) {
  runtime::ParamStore store(p);
  for (const std::string& set : sets) {
    const std::string name = set.substr(0, set.find('='));
    if (name.rfind("work_", 0) != 0 && name.rfind("tool_", 0) != 0 && name.rfind("pivot_", 0) != 0) {
      error = "--set takes the frames' parameters here (work_*, tool_*, pivot_*), not '" + name + "'";
      return false;
    }
    ParamAssignment a;
    if (!assign_param(store, set, a, error)) return false;
  }
  out = store.values().frames;
  return true;
}

}  // namespace stewart::apps
