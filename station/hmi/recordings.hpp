// The HMI's recordings (HmiBridge's room for them): one MCAP recording of the link at a time
// into the recordings folder, the folder's list, and replays of its files to the tabs that
// ask, each tab its own, a few at once. Names are checked (recording_name_ok): a tab can
// neither write nor read outside the folder.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "hmi/hmi_server.hpp"
#include "link/link_session.hpp"
#include "params/profile.hpp"
#include "record/link_recorder.hpp"
#include "record/replay_transport.hpp"

namespace stewart::hmi {

class Recordings {
 public:
  static constexpr std::size_t kMaxReplays = 4;
  static constexpr int kMaxListed = 500;  // the first entries of the folder

  // What a request came to: the answer's words and its extra fields.
  struct Result {
    bool ok = false;
    std::string text;
    nlohmann::ordered_json extra = nlohmann::ordered_json::object();
  };

  Recordings(const params::Profile& profile, std::string dir) : profile_(profile), dir_(std::move(dir)) {}

  // Records the session's link into a new file named by the local time, made in the folder
  // (which is made if need be). Refused while recording, or while the link is recorded
  // otherwise (stewartctl --record).
  Result start(station::LinkSession& session, const char* writer);
  Result stop(station::LinkSession& session);
  // At the end: the file closed, its name (empty when nothing was recording).
  std::string close(station::LinkSession& session);
  Result list() const;

  Result replay(std::uint64_t tab, const std::string& file, double speed);
  void stop_replay(std::uint64_t tab) { replays_.erase(tab); }
  // Each replay's new frame to its tab, and "replay_end" to a tab whose file has ended.
  void pump(HmiServer& server);
  bool replaying() const { return !replays_.empty(); }

  bool recording() const { return recorder_ != nullptr; }
  const std::string& dir() const { return dir_; }
  // {"file", "messages"} of the recording, or null.
  nlohmann::ordered_json status_json() const;

 private:
  struct Replay {
    std::unique_ptr<record::ReplayTransport> transport;
    std::unique_ptr<station::LinkSession> session;
    std::string file;
  };

  const params::Profile& profile_;
  std::string dir_;
  std::unique_ptr<record::LinkRecorder> recorder_;
  std::string recording_file_;
  std::map<std::uint64_t, Replay> replays_;
};

}  // namespace stewart::hmi
