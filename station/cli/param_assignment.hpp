// NAME=VALUE on a command line (stewart_sim --set, stewart_model loop --set): a parameter of
// the table (docs/parameters.md) set in a parameter store as the firmware sets it in IDLE,
// so that what the firmware would refuse is refused before anything runs, in its words.
#pragma once

#include <cstdint>
#include <string>

#include "cli/parse_number.hpp"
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

}  // namespace stewart::apps
