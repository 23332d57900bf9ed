#include "link/twin_process.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <climits>

#include "link/link_transport.hpp"

namespace stewart::station {

namespace {

// A UDP port the kernel just gave out on loopback: free a moment ago, and the twin binds
// it straight after (a race only with another program doing the same).
std::uint16_t free_udp_port() {
  std::string error;
  const int fd = open_bound_udp("127.0.0.1", 0, error);
  if (fd < 0) return 0;
  const std::uint16_t port = bound_port(fd);
  close(fd);
  return port;
}

}  // namespace

std::string own_folder() {
  char path[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", path, sizeof path - 1);
  if (n <= 0) return "";
  path[n] = '\0';
  std::string s(path);
  return s.substr(0, s.rfind('/') + 1);
}

bool TwinProcess::start(const std::string& key_file, const std::vector<std::string>& extra, std::string& error,
                        const std::string& program_path) {
  port_ = free_udp_port();
  if (port_ == 0) {
    error = "no free UDP port on loopback for the twin";
    return false;
  }
  std::string program = program_path;
  if (program.empty()) {
    program = own_folder() + "stewart_sim";
    if (access(program.c_str(), X_OK) != 0) program = "stewart_sim";
  }
  std::vector<std::string> args = {program, "--realtime", "--link", "udp:127.0.0.1:" + std::to_string(port_)};
  if (!key_file.empty()) {
    args.push_back("--key");
    args.push_back(key_file);
  }
  args.insert(args.end(), extra.begin(), extra.end());
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  argv.push_back(nullptr);
  const int devnull = open("/dev/null", O_WRONLY | O_CLOEXEC);
  const bool ok = child_.spawn(argv.data(), -1, devnull, {}, error);
  if (devnull >= 0) close(devnull);
  started_ = ok;
  return ok;
}

TwinProcess::~TwinProcess() {
  if (started_) child_.stop(2000);
}

}  // namespace stewart::station
