// stewartctl serve: the browser HMI, bridged to the link.
#include "stewartctl/ctl.hpp"

#include <unistd.h>
#include <cstdio>

#include "hmi/hmi_bridge.hpp"
#include "hmi/hmi_server.hpp"
#include "shared/shared_link.hpp"

namespace stewart::ctl {

int verb_serve(const Options& o, const ServeOptions& so) {
  hmi::HmiServerConfig sc;
  sc.listen = so.listen;
  sc.allow_remote = so.allow_remote;
  sc.web_root = so.web_root;
  sc.vendor_root = so.web_root + "/node_modules";
  if (access((sc.web_root + "/index.html").c_str(), R_OK) != 0) {
    throw UsageError{"serve: no page in " + sc.web_root + " (--web-root names the folder with index.html)"};
  }
  if (access((sc.vendor_root + "/three/build/three.module.js").c_str(), R_OK) != 0 ||
      access((sc.vendor_root + "/uplot/dist/uPlot.esm.js").c_str(), R_OK) != 0) {
    std::fprintf(stderr, "stewartctl: serve: the page's libraries are not in %s (toolchain/deps.sh installs them)\n",
                 sc.vendor_root.c_str());
    return kExitFailed;
  }
  Connection c(o);
  int rc = c.open();
  if (rc < 0) rc = c.attach();
  if (rc >= 0) return rc;
  // Served beyond loopback, every request needs this start's token (hmi_server.hpp).
  const bool remote = so.allow_remote;
  if (remote) sc.token = hmi::make_token();
  hmi::HmiServer server;
  std::string error;
  if (!server.start(sc, error)) throw UsageError{error};
  hmi::BridgeConfig bc;
  bc.link_name = c.name();
  bc.recordings_dir = so.recordings;
  bc.timeout_ms = c.timeout_ms();
  bc.live = c.live();
  hmi::HmiBridge bridge(c.session(), server, c.profile(), bc);
  station::SharedLink shared(c.session(), bridge.arbiter());
  if (so.share != "off") {
    if (shared.open(so.share, error)) {
      bridge.set_shared(&shared);
    } else if (so.share_named) {
      throw UsageError{error};
    } else {
      // The default's port taken (another serve shares another platform): the page still works.
      std::fprintf(stderr, "stewartctl: %s; not shared\n", error.c_str());
    }
  }
  std::fprintf(stderr,
               "stewartctl: the HMI is at %s%s\nstewartctl: Ctrl-C stops serving (a moving platform is disarmed)\n",
               server.url().c_str(),
               remote ? "  (the token is this start's; anyone with this address can move the platform)" : "");
  if (shared.is_open())
    std::fprintf(stderr, "stewartctl: this machine's programs share the platform with --shared %s\n",
                 shared.address().c_str());
  json out{{"verb", "serve"}, {"url", server.url()}, {"port", server.port()}};
  if (shared.is_open()) out["shared"] = shared.address();
  if (o.json) print_json(out);
  std::fflush(stdout);
  while (g_interrupted == 0) bridge.step(5);
  bridge.finish("interrupted");
  // A moment for the last messages to reach the tabs.
  c.session().poll(50);
  server.stop();
  return kExitOk;
}

}  // namespace stewart::ctl
