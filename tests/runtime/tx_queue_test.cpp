// The link's outgoing queue (runtime/tx_queue.hpp): whole frames in, bytes out in order, a
// message that does not fit dropped whole.
#include <gtest/gtest.h>

#include <vector>

#include "protocol/link_frame.hpp"
#include "runtime/tx_queue.hpp"

namespace stewart::runtime {
namespace {

std::vector<std::uint8_t> payload_of(std::size_t n, std::uint8_t seed) {
  std::vector<std::uint8_t> p(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = static_cast<std::uint8_t>(seed + i);
  return p;
}

// Every payload the bytes hold, decoded as a host would.
std::vector<std::vector<std::uint8_t>> decode_all(const std::vector<std::uint8_t>& bytes) {
  std::vector<std::vector<std::uint8_t>> out;
  protocol::LinkDecoder d;
  d.feed(bytes.data(), bytes.size(), [&](const std::uint8_t* p, std::size_t n) { out.emplace_back(p, p + n); });
  return out;
}

TEST(TxQueue, FramesComeOutWholeAndInOrderAcrossTheWrap) {
  TxQueue q;
  std::vector<std::uint8_t> taken;
  std::vector<std::vector<std::uint8_t>> sent;
  // 300-byte payloads through a 2048-byte ring, taken in odd-sized pieces: the ring wraps
  // several times.
  for (int k = 0; k < 40; ++k) {
    const auto p = payload_of(300, static_cast<std::uint8_t>(k));
    ASSERT_TRUE(q.push(p.data(), p.size())) << k;
    sent.push_back(p);
    std::uint8_t piece[331];  // a little more than a frame: the queue never fills
    const std::size_t n = q.take(piece, sizeof piece);
    taken.insert(taken.end(), piece, piece + n);
  }
  std::uint8_t rest[TxQueue::kCapacity];
  const std::size_t n = q.take(rest, sizeof rest);
  taken.insert(taken.end(), rest, rest + n);
  EXPECT_EQ(q.queued(), 0U);
  EXPECT_EQ(decode_all(taken), sent);
}

TEST(TxQueue, AMessageThatDoesNotFitIsDroppedWhole) {
  TxQueue q;
  const auto big = payload_of(protocol::kLinkMaxPayload, 7);
  int pushed = 0;
  while (q.push(big.data(), big.size())) ++pushed;
  EXPECT_EQ(pushed, 3);  // three frames of 518 bytes in 2048, not a fourth
  const std::size_t before = q.queued();
  EXPECT_FALSE(q.push(big.data(), big.size()));
  EXPECT_EQ(q.queued(), before);
  // A small one still fits in what is left.
  const auto small = payload_of(10, 1);
  EXPECT_TRUE(q.push(small.data(), small.size()));
  std::vector<std::uint8_t> all(q.queued());
  ASSERT_EQ(q.take(all.data(), all.size()), all.size());
  const auto frames = decode_all(all);
  ASSERT_EQ(frames.size(), 4U);
  EXPECT_EQ(frames.back(), small);
}

TEST(TxQueue, WhatCannotBeFramedIsRefusedAndNothingChanges) {
  TxQueue q;
  const auto too_long = payload_of(protocol::kLinkMaxPayload + 1, 0);
  EXPECT_FALSE(q.push(too_long.data(), too_long.size()));
  EXPECT_EQ(q.queued(), 0U);
  EXPECT_EQ(q.take(nullptr, 100), 0U);
  std::uint8_t out[8];
  EXPECT_EQ(q.take(out, sizeof out), 0U);
}

}  // namespace
}  // namespace stewart::runtime
