#include "hmi/recordings.hpp"

#include <dirent.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>

#include "hmi/hmi_requests.hpp"
#include "hmi/hmi_tables.hpp"
#include "link/telemetry_view.hpp"

namespace stewart::hmi {

using json = nlohmann::ordered_json;

Recordings::Result Recordings::start(station::LinkSession& session, const char* writer) {
  if (recorder_) return {false, "already recording to " + recording_file_};
  if (session.tap() != nullptr) return {false, "stewartctl is already recording this link (--record)"};
  if (::mkdir(dir_.c_str(), 0755) != 0 && errno != EEXIST) {
    return {false, "cannot make the folder " + dir_ + ": " + std::strerror(errno)};
  }
  char name[64];
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  std::strftime(name, sizeof name, "stewart-%Y%m%d-%H%M%S.mcap", &tm);
  auto rec = std::make_unique<record::LinkRecorder>(profile_);
  if (!rec->open(dir_ + "/" + name, writer)) return {false, "cannot record: " + rec->error()};
  recorder_ = std::move(rec);
  recording_file_ = name;
  session.set_tap(recorder_.get());
  return {true, "recording to " + dir_ + "/" + name, {{"file", name}}};
}

Recordings::Result Recordings::stop(station::LinkSession& session) {
  if (!recorder_) return {false, "not recording"};
  session.set_tap(nullptr);
  const bool ok = recorder_->close();
  Result r{ok,
           recording_file_ + ": " + std::to_string(recorder_->messages()) + " messages" +
               (ok ? "" : ", NOT closed: " + recorder_->error()),
           {{"file", recording_file_}, {"messages", recorder_->messages()}}};
  recorder_.reset();
  recording_file_.clear();
  return r;
}

std::string Recordings::close(station::LinkSession& session) {
  if (!recorder_) return std::string();
  session.set_tap(nullptr);
  recorder_->close();
  recorder_.reset();
  std::string file;
  file.swap(recording_file_);
  return file;
}

Recordings::Result Recordings::list() const {
  json files = json::array();
  if (DIR* d = ::opendir(dir_.c_str())) {
    for (int k = 0; k < kMaxListed; ++k) {
      const dirent* e = ::readdir(d);
      if (e == nullptr) break;
      const std::string n = e->d_name;
      struct stat st {};
      if (!recording_name_ok(n) || ::stat((dir_ + "/" + n).c_str(), &st) != 0 || !S_ISREG(st.st_mode)) continue;
      files.push_back({{"file", n}, {"bytes", st.st_size}, {"mtime", st.st_mtime}});
    }
    ::closedir(d);
  }
  std::sort(files.begin(), files.end(), [](const json& a, const json& b) { return a["file"] > b["file"]; });
  const std::string text = std::to_string(files.size()) + " recordings in " + dir_;
  return {true, text, {{"files", std::move(files)}, {"dir", dir_}}};
}

Recordings::Result Recordings::replay(std::uint64_t tab, const std::string& file, double speed) {
  if (replays_.size() >= kMaxReplays && replays_.count(tab) == 0) return {false, "too many replays at once"};
  if (file == recording_file_) return {false, "that recording is still being written"};
  Replay rp;
  rp.transport = std::make_unique<record::ReplayTransport>();
  if (!rp.transport->open(dir_ + "/" + file, speed)) return {false, rp.transport->error()};
  rp.session = std::make_unique<station::LinkSession>(*rp.transport, nullptr);
  rp.file = file;
  const double length = rp.transport->duration_s();
  replays_[tab] = std::move(rp);
  return {true, "replaying " + file, {{"duration_s", length}, {"file", file}}};
}

void Recordings::pump(HmiServer& server) {
  for (auto it = replays_.begin(); it != replays_.end();) {
    Replay& rp = it->second;
    const std::uint32_t before = rp.session->health().telemetry;
    rp.session->poll(0);
    if (rp.session->health().telemetry != before) {
      server.send(it->first, telemetry_message("replay", rp.session->telemetry(), station::host_now_ns()).dump(), true);
    }
    if (rp.transport->finished()) {
      server.send(it->first, json{{"type", "replay_end"}, {"why", "finished"}, {"file", rp.file}}.dump());
      it = replays_.erase(it);
    } else {
      ++it;
    }
  }
}

json Recordings::status_json() const {
  if (!recorder_) return nullptr;
  return {{"file", recording_file_}, {"messages", recorder_->messages()}};
}

}  // namespace stewart::hmi
