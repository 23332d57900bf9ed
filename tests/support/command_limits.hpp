// The default profile's command limits, built once: what the tests of the firmware's
// command check and workspace queries judge poses against.
#pragma once

#include "runtime/command_check.hpp"

namespace stewart::test {

inline const runtime::CommandLimits& default_limits() {
  static const runtime::CommandLimits l = runtime::make_command_limits(params::kDefault);
  return l;
}

}  // namespace stewart::test
