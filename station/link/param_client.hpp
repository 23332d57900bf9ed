// The parameter verbs of a host tool over a LinkSession: the whole table read page by page,
// a parameter named by its name or its id, and backups as JSON files that are checked
// against the platform's own table (names, types, ranges, writability) before a single
// value is sent.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "protocol/link_messages.hpp"
#include "link/link_session.hpp"

namespace stewart::station {

struct ParamRow {
  std::uint16_t id = 0;
  bool integer = false;
  std::uint8_t modes = 0;  // params::kIn* bits; 0: read-only (compiled in)
  double value = 0, default_value = 0, min = 0, max = 0;
  bool modified = false;
  std::string name, unit;
};

// The whole table; false with `error` when a page is refused or does not come.
bool read_param_table(LinkSession& s, int timeout_ms, std::vector<ParamRow>& rows, std::string& error);
// "kp_duty_per_m", or a decimal id; nullptr when neither names a row.
const ParamRow* find_row(const std::vector<ParamRow>& rows, const std::string& name_or_id);
// Where a set is accepted, in words ("idle, fault, boot, init", "any mode", "read-only").
std::string modes_text(std::uint8_t modes);

nlohmann::ordered_json row_json(const ParamRow& r);
// A backup: {"format": "stewart-params", "version": 1, "params": {name: value, ...}} with
// every row that can be set.
nlohmann::ordered_json backup_json(const std::vector<ParamRow>& rows);

struct RestoreStep {
  const ParamRow* row;
  double value;
};
// Checks a backup against the platform's table: the format, every name known and
// settable, every value a number of the row's type inside its range. Returns the sets it
// takes (values already equal are left out), or false with every problem in `problems`.
bool plan_restore(const nlohmann::ordered_json& backup, const std::vector<ParamRow>& rows,
                  std::vector<RestoreStep>& steps, std::vector<std::string>& problems);

// One step as sent, and the platform's answer.
struct RestoreResult {
  const ParamRow* row;
  double value;
  Outcome outcome;
};
// Sends each step's param_set in turn and waits for its answer; a refused step does not
// stop the ones after it (every value that can be put back is).
std::vector<RestoreResult> send_restore(LinkSession& s, const std::vector<RestoreStep>& steps, int timeout_ms);

}  // namespace stewart::station
