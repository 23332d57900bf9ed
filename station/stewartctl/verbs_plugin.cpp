// stewartctl controller and estimator: the firmware's controllers and estimators (their
// tables, control/controller_table.hpp and estimation/estimator_table.hpp), and choosing one
// (the controller in IDLE; the estimator in IDLE, which starts INIT again). The platform
// keeps the choice until another is made or it restarts.
#include <cstddef>
#include <cstdio>
#include <string>

#include "control/controller_table.hpp"
#include "estimation/estimator_table.hpp"
#include "link/plugin_names.hpp"
#include "link/telemetry_view.hpp"
#include "stewartctl/ctl.hpp"

namespace stewart::ctl {

namespace {

// The table as this stewartctl was built with it (no link needed) without a name; with
// one, the row of that name selected by `type`, its id in the command's `field`.
template <class Row, std::size_t N>
int list_or_select(const Options& o, const Row (&table)[N], const char* verb, const char* plural,
                   const std::string& name, MsgType type, std::uint8_t protocol::Command::*field) {
  if (name.empty()) {
    if (o.json) {
      json list = json::array();
      for (const Row& r : table) list.push_back({{"id", static_cast<int>(r.id)}, {"name", r.name}, {"about", r.about}});
      print_json({{"verb", verb}, {plural, list}});
    } else {
      for (const Row& r : table) std::printf("%3d  %-14s %s\n", static_cast<int>(r.id), r.name, r.about);
    }
    return kExitOk;
  }
  const Row* row = params::row_named(table, name.c_str());
  if (row == nullptr) {
    throw UsageError{"unknown " + std::string(verb) + " '" + name + "' (" + station::names_in(table) + ")"};
  }
  Connection c(o);
  int rc = c.open();
  if (rc < 0) rc = c.attach(false);
  if (rc >= 0) return rc;
  protocol::Command sel = protocol::make_command(type);
  sel.*field = static_cast<std::uint8_t>(row->id);
  return report(o, verb, c.session().request(sel, c.timeout_ms()), {{verb, name}});
}

}  // namespace

int verb_controller(const Options& o, const std::string& name) {
  return list_or_select(o, control::kControllerTable, "controller", "controllers", name, MsgType::select_controller,
                        &protocol::Command::controller);
}

int verb_estimator(const Options& o, const std::string& name) {
  return list_or_select(o, estimation::kEstimatorTable, "estimator", "estimators", name, MsgType::select_estimator,
                        &protocol::Command::estimator);
}

}  // namespace stewart::ctl
