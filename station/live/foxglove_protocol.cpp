#include "live/foxglove_protocol.hpp"

#include <nlohmann/json.hpp>

namespace stewart::station {

namespace {

using nlohmann::json;

// A JSON number that is a whole uint32 (ids); false for anything else.
bool as_id(const json& v, std::uint32_t& out) {
  if (!v.is_number_integer() && !v.is_number_unsigned()) return false;
  if (v.is_number_unsigned()) {
    const auto u = v.get<std::uint64_t>();
    if (u > 0xFFFFFFFFULL) return false;
    out = static_cast<std::uint32_t>(u);
    return true;
  }
  const auto i = v.get<std::int64_t>();
  if (i < 0 || i > 0xFFFFFFFFLL) return false;
  out = static_cast<std::uint32_t>(i);
  return true;
}

std::string trim(const std::string& s) {
  const std::size_t a = s.find_first_not_of(" \t");
  const std::size_t b = s.find_last_not_of(" \t");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

}  // namespace

std::string choose_subprotocol(const std::string& offered) {
  std::string best;
  std::size_t start = 0;
  while (start <= offered.size()) {
    const std::size_t comma = offered.find(',', start);
    const std::string p = trim(offered.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (p == kFoxgloveSubprotocol) return p;  // the one this implements, first choice
    if (p == kFoxgloveSdkSubprotocol) best = p;
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return best;
}

std::string server_info_json(const std::string& name, const std::string& session_id) {
  return json{{"op", "serverInfo"},
              {"name", name},
              {"capabilities", json::array()},
              {"metadata", {{"source", "stewartctl"}}},
              {"sessionId", session_id}}
      .dump();
}

std::string advertise_json(const std::vector<FoxgloveChannel>& channels) {
  json a = json::array();
  for (const FoxgloveChannel& c : channels) {
    a.push_back({{"id", c.id},
                 {"topic", c.topic},
                 {"encoding", c.encoding},
                 {"schemaName", c.schema_name},
                 {"schema", c.schema},
                 {"schemaEncoding", c.schema_encoding}});
  }
  return json{{"op", "advertise"}, {"channels", a}}.dump();
}

std::string status_json(int level, const std::string& message) {
  return json{{"op", "status"}, {"level", level}, {"message", message}}.dump(-1, ' ', false,
                                                                             json::error_handler_t::replace);
}

std::string message_data(std::uint32_t subscription_id, std::uint64_t timestamp_ns, const std::string& payload) {
  std::string m;
  m.reserve(13 + payload.size());
  m.push_back(static_cast<char>(0x01));
  for (int i = 0; i < 4; ++i) m.push_back(static_cast<char>((subscription_id >> (8 * i)) & 0xFFU));
  for (int i = 0; i < 8; ++i) m.push_back(static_cast<char>((timestamp_ns >> (8 * i)) & 0xFFU));
  m += payload;
  return m;
}

FoxgloveSubscriptions::Result FoxgloveSubscriptions::apply(const std::string& text,
                                                           const std::vector<FoxgloveChannel>& channels) {
  Result r;
  if (text.size() > kFoxgloveMaxClientMessage) {
    r.errors.push_back("message of " + std::to_string(text.size()) + " bytes refused (at most " +
                       std::to_string(kFoxgloveMaxClientMessage) + ")");
    return r;
  }
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    r.errors.push_back("not a JSON object");
    return r;
  }
  const auto op = j.find("op");
  if (op == j.end() || !op->is_string()) {
    r.errors.push_back("no \"op\"");
    return r;
  }
  const std::string name = op->get<std::string>();
  if (name == "subscribe") {
    const auto subs = j.find("subscriptions");
    if (subs == j.end() || !subs->is_array()) {
      r.errors.push_back("subscribe: no \"subscriptions\" array");
      return r;
    }
    for (const json& s : *subs) {
      std::uint32_t id = 0, channel = 0;
      if (!s.is_object() || !s.contains("id") || !s.contains("channelId") || !as_id(s["id"], id) ||
          !as_id(s["channelId"], channel)) {
        r.errors.push_back("subscribe: each subscription needs a whole \"id\" and \"channelId\"");
        continue;
      }
      bool known = false;
      for (const FoxgloveChannel& c : channels) known = known || c.id == channel;
      bool taken = false;
      for (const Sub& x : subs_) taken = taken || x.id == id || x.channel == channel;
      if (!known) {
        r.errors.push_back("subscribe: no channel " + std::to_string(channel));
      } else if (taken) {
        r.errors.push_back("subscribe: subscription " + std::to_string(id) + " or channel " + std::to_string(channel) +
                           " is already subscribed");
      } else if (subs_.size() >= kFoxgloveMaxSubscriptions) {
        r.errors.push_back("subscribe: too many subscriptions");
      } else {
        subs_.push_back(Sub{id, channel});
        r.changed = true;
      }
    }
    return r;
  }
  if (name == "unsubscribe") {
    const auto ids = j.find("subscriptionIds");
    if (ids == j.end() || !ids->is_array()) {
      r.errors.push_back("unsubscribe: no \"subscriptionIds\" array");
      return r;
    }
    for (const json& v : *ids) {
      std::uint32_t id = 0;
      if (!as_id(v, id)) {
        r.errors.push_back("unsubscribe: ids are whole numbers");
        continue;
      }
      bool found = false;
      for (std::size_t i = 0; i < subs_.size(); ++i) {
        if (subs_[i].id == id) {
          subs_.erase(subs_.begin() + static_cast<std::ptrdiff_t>(i));
          found = true;
          r.changed = true;
          break;
        }
      }
      if (!found) r.errors.push_back("unsubscribe: no subscription " + std::to_string(id));
    }
    return r;
  }
  r.errors.push_back("operation \"" + name.substr(0, 64) + "\" is not supported by this server (it only streams)");
  return r;
}

bool FoxgloveSubscriptions::subscription_for(std::uint32_t channel_id, std::uint32_t& subscription_id) const {
  for (const Sub& s : subs_) {
    if (s.channel == channel_id) {
      subscription_id = s.id;
      return true;
    }
  }
  return false;
}

}  // namespace stewart::station
