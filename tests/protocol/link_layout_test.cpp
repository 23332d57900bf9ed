// The firmware's encoders and decoders (link_messages.cpp) against the layout they must
// follow (link_layout.hpp): for every message type, random bodies read by the layout's reader
// into the message's struct, encoded by the firmware, must give back the same bytes; and
// decoded by the firmware, then written by the layout's writer, the same bytes again. A field
// out of order, of another width, or missing in either fails here, not on the bench.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "protocol/link_messages.hpp"

namespace stewart::protocol {
namespace {

constexpr int kBodiesPerType = 200;

std::vector<std::uint8_t> random_message(MsgType t, std::mt19937& rng) {
  std::vector<std::uint8_t> m(message_size(t));
  for (std::uint8_t& b : m) b = static_cast<std::uint8_t>(rng());
  m[0] = static_cast<std::uint8_t>(t);
  m[1] = kLinkVersion;
  return m;
}

// The header (type, version, seq) and then the body, by the layout.
template <class S, class Body>
void read_by_layout(const std::vector<std::uint8_t>& m, S& s, Body body) {
  ByteReader r(m.data() + 2);
  s.seq = r.u16();
  body(r, &s);
}

template <class S, class Body>
std::vector<std::uint8_t> write_by_layout(MsgType t, const S& s, Body body) {
  std::vector<std::uint8_t> m(message_size(t), 0);
  ByteWriter w(m.data());
  w.u8(static_cast<std::uint8_t>(t));
  w.u8(kLinkVersion);
  w.u16(s.seq);
  body(w, &s);
  EXPECT_EQ(w.size(), m.size()) << to_string(t) << ": the layout's body is not the message's size";
  return m;
}

#define LAYOUT_READER(BODY) []([[maybe_unused]] ByteReader& r, [[maybe_unused]] auto* msg) { BODY(STEWART_WIRE_GET) }
#define LAYOUT_WRITER(BODY) \
  []([[maybe_unused]] ByteWriter& w, [[maybe_unused]] const auto* msg) { BODY(STEWART_WIRE_PUT) }

TEST(LinkLayout, EveryCommandEncodesAndDecodesAsItsBodyDeclares) {
  std::mt19937 rng(1);
  int types = 0;
#define CHECK_COMMAND(name, code, body, what)                                          \
  {                                                                                    \
    ++types;                                                                           \
    for (int k = 0; k < kBodiesPerType; ++k) {                                         \
      const std::vector<std::uint8_t> m = random_message(MsgType::name, rng);          \
      Command c{};                                                                     \
      c.type = MsgType::name;                                                          \
      read_by_layout(m, c, LAYOUT_READER(body));                                       \
      std::vector<std::uint8_t> encoded(m.size() + 8, 0xA5);                           \
      ASSERT_EQ(encode_command(c, encoded.data(), encoded.size()), m.size()) << #name; \
      encoded.resize(m.size());                                                        \
      ASSERT_EQ(encoded, m) << #name << ": encode_command differs from the layout";    \
      Command d{};                                                                     \
      ASSERT_EQ(decode_command(m.data(), m.size(), d), LinkDecode::ok) << #name;       \
      ASSERT_EQ(write_by_layout(MsgType::name, d, LAYOUT_WRITER(body)), m)             \
          << #name << ": decode_command differs from the layout";                      \
    }                                                                                  \
  }
  STEWART_LINK_COMMANDS(CHECK_COMMAND)
#undef CHECK_COMMAND
  EXPECT_EQ(types, 21);
}

// The firmware's encoder and decoder of each report, by name.
std::size_t encode(const Reply& m, std::uint8_t* out, std::size_t n) { return encode_reply(m, out, n); }
std::size_t encode(const Telemetry& m, std::uint8_t* out, std::size_t n) { return encode_telemetry(m, out, n); }
std::size_t encode(const ParamPage& m, std::uint8_t* out, std::size_t n) { return encode_param_page(m, out, n); }
std::size_t encode(const ParamValue& m, std::uint8_t* out, std::size_t n) { return encode_param_value(m, out, n); }
std::size_t encode(const Timing& m, std::uint8_t* out, std::size_t n) { return encode_timing(m, out, n); }
std::size_t encode(const Frames& m, std::uint8_t* out, std::size_t n) { return encode_frames(m, out, n); }
LinkDecode decode(const std::uint8_t* p, std::size_t n, Reply& m) { return decode_reply(p, n, m); }
LinkDecode decode(const std::uint8_t* p, std::size_t n, Telemetry& m) { return decode_telemetry(p, n, m); }
LinkDecode decode(const std::uint8_t* p, std::size_t n, ParamPage& m) { return decode_param_page(p, n, m); }
LinkDecode decode(const std::uint8_t* p, std::size_t n, ParamValue& m) { return decode_param_value(p, n, m); }
LinkDecode decode(const std::uint8_t* p, std::size_t n, Timing& m) { return decode_timing(p, n, m); }
LinkDecode decode(const std::uint8_t* p, std::size_t n, Frames& m) { return decode_frames(p, n, m); }

// What a report's struct needs besides its fields: a reply knows its type; a page has at
// most kParamPageEntries valid entries (the decoder refuses more: tested in link_messages_test).
void prepare(Reply& m, MsgType t) { m.type = t; }
template <class S>
void prepare(S&, MsgType) {}
void fix_random_body(std::vector<std::uint8_t>& m, MsgType t) {
  if (t == MsgType::param_page) m[kLinkHeaderSize + 6] %= static_cast<std::uint8_t>(kParamPageEntries + 1);
}

TEST(LinkLayout, EveryReportEncodesAndDecodesAsItsBodyDeclares) {
  std::mt19937 rng(2);
  int types = 0;
#define CHECK_REPORT(name, code, S, body, what)                                             \
  {                                                                                         \
    ++types;                                                                                \
    for (int k = 0; k < kBodiesPerType; ++k) {                                              \
      std::vector<std::uint8_t> m = random_message(MsgType::name, rng);                     \
      fix_random_body(m, MsgType::name);                                                    \
      S s{};                                                                                \
      prepare(s, MsgType::name);                                                            \
      read_by_layout(m, s, LAYOUT_READER(body));                                            \
      std::vector<std::uint8_t> encoded(m.size() + 8, 0xA5);                                \
      ASSERT_EQ(encode(s, encoded.data(), encoded.size()), m.size()) << #name;              \
      encoded.resize(m.size());                                                             \
      ASSERT_EQ(encoded, m) << #name << ": the firmware's encoder differs from the layout"; \
      S d{};                                                                                \
      ASSERT_EQ(decode(m.data(), m.size(), d), LinkDecode::ok) << #name;                    \
      ASSERT_EQ(write_by_layout(MsgType::name, d, LAYOUT_WRITER(body)), m)                  \
          << #name << ": the firmware's decoder differs from the layout";                   \
    }                                                                                       \
  }
  STEWART_LINK_REPORTS(CHECK_REPORT)
#undef CHECK_REPORT
  EXPECT_EQ(types, 7);
}

TEST(LinkLayout, NamesAndCodesComeFromTheLists) {
  int n = 0;
  // Commands below 0x80, reports from 0x80: the direction is in the code.
#define CHECK_NAME(name, code, ...)                                 \
  EXPECT_STREQ(to_string(static_cast<MsgType>(code)), #name);       \
  EXPECT_GT(message_size(static_cast<MsgType>(code)), 0U) << #name; \
  ++n;
#define CHECK_COMMAND_CODE(name, code, ...) EXPECT_LT((code), 0x80) << #name;
#define CHECK_REPORT_CODE(name, code, ...) EXPECT_GE((code), 0x80) << #name;
  STEWART_LINK_COMMANDS(CHECK_NAME)
  STEWART_LINK_REPORTS(CHECK_NAME)
  STEWART_LINK_COMMANDS(CHECK_COMMAND_CODE)
  STEWART_LINK_REPORTS(CHECK_REPORT_CODE)
#undef CHECK_NAME
#undef CHECK_COMMAND_CODE
#undef CHECK_REPORT_CODE
  EXPECT_EQ(n, 28);
  // Every other code is unknown: no size, no name.
  int unknown = 0;
  for (int code = 0; code < 256; ++code) {
    if (message_size(static_cast<MsgType>(code)) == 0) {
      ++unknown;
      EXPECT_STREQ(to_string(static_cast<MsgType>(code)), "unknown") << code;
    }
  }
  EXPECT_EQ(unknown, 256 - 28);
  int reasons = 0;
#define CHECK_NACK(name, code, words)                    \
  EXPECT_STREQ(to_string(NackReason::name), #name);      \
  EXPECT_EQ(static_cast<int>(NackReason::name), (code)); \
  EXPECT_GT(std::strlen(words), 0U) << #name;            \
  ++reasons;
  STEWART_NACK_REASONS(CHECK_NACK)
#undef CHECK_NACK
  EXPECT_EQ(reasons, 38);
}

}  // namespace
}  // namespace stewart::protocol
