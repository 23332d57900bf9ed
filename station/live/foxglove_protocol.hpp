// The Foxglove WebSocket protocol (foxglove.websocket.v1, as its specification of 2024
// describes it), the part a live data source needs: Server Info, Advertise, Status and
// binary Message Data from the server; Subscribe and Unsubscribe from the client. Pure
// functions and one table, no sockets, so that every byte a client can send is fuzzed here
// (tests/fuzz/fuzz_foxglove_ops.cpp) before the server (foxglove_server.hpp) acts on it.
//
// A client can change only what it receives: there is no client publishing, no parameters
// and no services, so nothing that arrives over this socket ever reaches the platform.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace stewart::station {

inline constexpr const char* kFoxgloveSubprotocol = "foxglove.websocket.v1";
inline constexpr const char* kFoxgloveSdkSubprotocol = "foxglove.sdk.v1";
// Limits on what a client may send or hold: larger text is refused before it is parsed.
inline constexpr std::size_t kFoxgloveMaxClientMessage = 64 * 1024;
inline constexpr std::size_t kFoxgloveMaxSubscriptions = 64;

struct FoxgloveChannel {
  std::uint32_t id;
  std::string topic;
  std::string encoding;  // "json"
  std::string schema_name;
  std::string schema;
  std::string schema_encoding;  // "jsonschema"
};

// The subprotocol to answer with, from the client's Sec-WebSocket-Protocol header (a comma
// separated list); empty when it offers neither of ours.
std::string choose_subprotocol(const std::string& offered);

std::string server_info_json(const std::string& name, const std::string& session_id);
std::string advertise_json(const std::vector<FoxgloveChannel>& channels);
// level 0 info, 1 warning, 2 error.
std::string status_json(int level, const std::string& message);
// opcode 0x01 | u32 subscription | u64 timestamp ns | payload, little-endian.
std::string message_data(std::uint32_t subscription_id, std::uint64_t timestamp_ns, const std::string& payload);

// One client's subscriptions, and what its text messages do to them.
class FoxgloveSubscriptions {
 public:
  struct Result {
    bool changed = false;
    std::vector<std::string> errors;  // each sent back as a Status (level 2)
  };
  // Applies one text message from the client against the advertised channel ids. Anything
  // malformed is an error in words and changes nothing of what it names.
  Result apply(const std::string& text, const std::vector<FoxgloveChannel>& channels);
  // The subscription id this client has for `channel_id`, or false.
  bool subscription_for(std::uint32_t channel_id, std::uint32_t& subscription_id) const;
  std::size_t size() const { return subs_.size(); }

 private:
  struct Sub {
    std::uint32_t id, channel;
  };
  std::vector<Sub> subs_;
};

}  // namespace stewart::station
