// What the controller table (control/controller_table.hpp) and the estimator table
// (estimation/estimator_table.hpp) share: each is a list of rows {id, name, about}, with
// the ids 0, 1, 2, ... in order, and each row's own parameters in a block of link ids.
// Light (no Eigen): the station's programs include both tables.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace stewart::params {

// Each plug-in has this many parameter ids from its table's base, the row's index within it:
// rows may be added to a plug-in's list, never renumbered.
inline constexpr int kPluginParamStride = 20;
// The bases: the controllers' block, then the estimators', both clear of the fixed rows
// (params/param_table.cpp, ids below 100).
inline constexpr std::uint16_t kControllerParamBase = 200;
inline constexpr std::uint16_t kEstimatorParamBase = 400;

constexpr std::uint16_t plugin_param_id(std::uint16_t base, int plugin, int index) {
  return static_cast<std::uint16_t>(base + kPluginParamStride * plugin + index);
}

// A table's ids are its rows: row i has id i.
template <class Row, std::size_t N>
constexpr bool ids_are_rows(const Row (&table)[N]) {
  for (std::size_t i = 0; i < N; ++i) {
    if (static_cast<std::size_t>(table[i].id) != i) return false;
  }
  return true;
}

// The row of this name; nullptr if there is none (or no name).
template <class Row, std::size_t N>
const Row* row_named(const Row (&table)[N], const char* name) {
  if (name == nullptr) return nullptr;
  for (const Row& r : table) {
    if (std::strcmp(name, r.name) == 0) return &r;
  }
  return nullptr;
}

}  // namespace stewart::params

// X(plugin, index, field, "name", "unit", min, max, default, "meaning"): a parameter row of a
// plug-in's list. These expand a list into a struct's fields and into compile-time checks.
#define STEWART_PLUGIN_PARAM_FIELD(plugin, index, field, name, unit, min, max, value, meaning) double field = value;
#define STEWART_PLUGIN_PARAM_CHECK(plugin, index, field, name, unit, min, max, value, meaning) \
  static_assert((index) >= 0 && (index) < ::stewart::params::kPluginParamStride,               \
                name ": a plug-in has at most 20 parameters");                                 \
  static_assert((min) <= (value) && (value) <= (max), name ": default outside its range");
// A plug-in without parameters names this as its list.
#define STEWART_NO_PARAMS(X)
