// The reference generator's scenarios as the link numbers them (protocol::ScenarioId), one
// mapping for the firmware, the simulator and the log decoder.
#pragma once

#include <cstdint>

#include "control/reference.hpp"
#include "protocol/link_messages.hpp"

namespace stewart::runtime {

constexpr protocol::ScenarioId scenario_id(control::Scenario s) noexcept {
  switch (s) {
    case control::Scenario::step: return protocol::ScenarioId::step;
    case control::Scenario::sine: return protocol::ScenarioId::sine;
    case control::Scenario::sine_paper: return protocol::ScenarioId::sine_paper;
    case control::Scenario::stream: return protocol::ScenarioId::stream;
    case control::Scenario::hold: break;
  }
  return protocol::ScenarioId::hold;
}

// False for a number that names no scenario.
constexpr bool scenario_from_id(std::uint8_t id, control::Scenario& out) noexcept {
  switch (static_cast<protocol::ScenarioId>(id)) {
    case protocol::ScenarioId::hold: out = control::Scenario::hold; return true;
    case protocol::ScenarioId::step: out = control::Scenario::step; return true;
    case protocol::ScenarioId::sine: out = control::Scenario::sine; return true;
    case protocol::ScenarioId::sine_paper: out = control::Scenario::sine_paper; return true;
    case protocol::ScenarioId::stream: out = control::Scenario::stream; return true;
    case protocol::ScenarioId::offboard: return false;  // the host's controller, not a scenario
  }
  return false;
}

}  // namespace stewart::runtime
