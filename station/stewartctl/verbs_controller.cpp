// stewartctl controller: the firmware's controllers (control/controller_table.hpp), and
// choosing one (IDLE only; the platform keeps it until another is chosen or it restarts).
#include <cstdio>
#include <string>

#include "control/controller_table.hpp"
#include "link/controller_names.hpp"
#include "link/telemetry_view.hpp"
#include "stewartctl/ctl.hpp"

namespace stewart::ctl {

int verb_controller(const Options& o, const std::string& name) {
  if (name.empty()) {
    // The table as this stewartctl was built with it: no link needed.
    if (o.json) {
      json list = json::array();
      for (const control::ControllerInfo& c : control::kControllerTable) {
        list.push_back({{"id", static_cast<int>(c.id)}, {"name", c.name}, {"about", c.about}});
      }
      print_json({{"verb", "controller"}, {"controllers", list}});
    } else {
      for (const control::ControllerInfo& c : control::kControllerTable) {
        std::printf("%3d  %-12s %s\n", static_cast<int>(c.id), c.name, c.about);
      }
    }
    return kExitOk;
  }
  control::ControllerId id{};
  if (!control::parse_controller(name.c_str(), id)) {
    throw UsageError{"unknown controller '" + name + "' (" + station::controller_names() + ")"};
  }
  Connection c(o);
  int rc = c.open();
  if (rc < 0) rc = c.attach(false);
  if (rc >= 0) return rc;
  protocol::Command sel = protocol::make_command(MsgType::select_controller);
  sel.controller = static_cast<std::uint8_t>(id);
  return report(o, "controller", c.session().request(sel, c.timeout_ms()), {{"controller", name}});
}

}  // namespace stewart::ctl
