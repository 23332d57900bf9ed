// The controllers' names for the host's words (help, errors, telemetry), from the
// firmware's table (control/controller_table.hpp). Header-only: the fuzzers and every
// program that parses a controller's name take it without linking the station.
#pragma once

#include <cstdint>
#include <string>

#include "control/controller_table.hpp"

namespace stewart::station {

// The controller's name; "unknown" for an id the table lacks (a newer firmware's).
inline const char* controller_name(std::uint8_t controller) {
  const control::ControllerInfo* c = control::controller_info(controller);
  return c != nullptr ? c->name : "unknown";
}

// Every controller's name, in the table's order, joined by ", ".
inline std::string controller_names() {
  std::string all;
  for (const control::ControllerInfo& c : control::kControllerTable) {
    all += (all.empty() ? "" : ", ") + std::string(c.name);
  }
  return all;
}

}  // namespace stewart::station
