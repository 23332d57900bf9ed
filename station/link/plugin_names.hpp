// The controllers' and estimators' names for the host's words (help, errors, telemetry), from
// the firmware's tables (control/controller_table.hpp, estimation/estimator_table.hpp).
// Header-only: the fuzzers and every program that parses a name take it without linking the
// station.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "control/controller_table.hpp"
#include "estimation/estimator_table.hpp"

namespace stewart::station {

// A row's name; "unknown" for an id the table lacks (a newer firmware's).
template <class Row, std::size_t N>
const char* name_in(const Row (&table)[N], std::uint8_t id) {
  return id < N ? table[id].name : "unknown";
}
// Every row's name, in the table's order, joined by ", ".
template <class Row, std::size_t N>
std::string names_in(const Row (&table)[N]) {
  std::string all;
  for (const Row& r : table) all += (all.empty() ? "" : ", ") + std::string(r.name);
  return all;
}

inline const char* controller_name(std::uint8_t controller) { return name_in(control::kControllerTable, controller); }
inline std::string controller_names() { return names_in(control::kControllerTable); }
inline const char* estimator_name(std::uint8_t estimator) { return name_in(estimation::kEstimatorTable, estimator); }
inline std::string estimator_names() { return names_in(estimation::kEstimatorTable); }

}  // namespace stewart::station
