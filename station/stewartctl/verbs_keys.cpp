// The key verbs: a key file made with no link, and a board given its key over a local line.
#include "stewartctl/ctl.hpp"

#include <unistd.h>
#include <cstdio>

#include "key_file.hpp"
#include "random_salt.hpp"
#include "link/key_store.hpp"

namespace stewart::ctl {

int verb_provision(const Options& o, bool generate) {
  if (o.twin) {
    throw UsageError{
        "provision-key: a twin started by stewartctl gets its key at start (the key file, or a fresh one "
        "for the session); stewartctl key generate makes a key file"};
  }
  if (o.udp.empty() == o.serial.empty())
    throw UsageError{"provision-key wants --serial DEVICE (or --udp to a twin on loopback)"};
  const std::string path = o.key_file.empty() ? station::default_key_path() : o.key_file;
  std::uint8_t key[protocol::kKeySize];
  const char* error = "";
  if (!bsp::read_key_file(path.c_str(), key, error)) {
    if (!generate || access(path.c_str(), F_OK) == 0) {
      std::fprintf(stderr, "stewartctl: %s: %s%s\n", path.c_str(), error, generate ? "" : kMakeAKey);
      return kExitFailed;
    }
    std::string gen_error;
    if (!station::generate_key_file(path, key, gen_error)) {
      std::fprintf(stderr, "stewartctl: %s\n", gen_error.c_str());
      return kExitFailed;
    }
    std::fprintf(stderr, "stewartctl: a new key in %s (mode 600): keep it, it is the platform's\n", path.c_str());
  }
  Connection c(o);
  const int rc = c.open(false);
  if (rc >= 0) return rc;
  protocol::Command p = protocol::make_command(MsgType::provision_key);
  p.key_id = static_cast<std::uint8_t>(o.key_id);
  for (std::size_t i = 0; i < protocol::kKeySize; ++i) p.key[i] = key[i];
  // Fresh at every provisioning: the platform's boot sessions derive from it, so the same
  // key provisioned again never opens a session it had before.
  if (!bsp::random_salt(p.salt, error)) {
    std::fprintf(stderr, "stewartctl: provision-key: %s\n", error);
    return kExitFailed;
  }
  const Outcome a = c.session().request(p, c.timeout_ms() * 3);
  return report(o, "provision-key", a, {{"key_id", o.key_id}, {"key_file", path}});
}

// A key file for a board, made here and nothing sent: `provision-key` gives it to the board.
int verb_key_generate(const Options& o) {
  const std::string path = o.key_file.empty() ? station::default_key_path() : o.key_file;
  std::uint8_t key[protocol::kKeySize];
  std::string error;
  if (!station::generate_key_file(path, key, error)) {
    // A key file is never replaced: the platform it was given to would stop obeying.
    std::fprintf(stderr, "stewartctl: key generate: %s%s\n", error.c_str(),
                 access(path.c_str(), F_OK) == 0 ? " (--key PATH makes one elsewhere)" : "");
    return kExitFailed;
  }
  if (o.json) {
    print_json({{"verb", "key generate"}, {"key_file", path}});
  } else {
    std::printf(
        "a new key in %s (mode 600): keep it, it will be the platform's.\n"
        "Give it to a Zynq over its serial line: stewartctl --serial DEVICE provision-key\n"
        "(a myRIO: docs/operating.md, Provisioning a key)\n",
        path.c_str());
  }
  return kExitOk;
}

}  // namespace stewart::ctl
