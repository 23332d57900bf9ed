// The mailbox: a reader that runs at any step of a post sees the previous value or the new
// one, whole, never a mixture; and a value posted is taken exactly once.
#include <gtest/gtest.h>

#include <cstdint>

#include "runtime/mailbox.hpp"

namespace stewart::runtime {
namespace {

// Every word carries the value's generation, so a torn copy shows as mixed words.
struct Wide {
  std::uint32_t word[37];
  std::uint8_t tail[3];  // the last word is three bytes and a padding byte
};

Wide make(std::uint32_t generation) {
  Wide w{};
  for (std::uint32_t& x : w.word) x = generation;
  for (std::uint8_t& t : w.tail) t = static_cast<std::uint8_t>(generation);
  return w;
}

bool whole(const Wide& w, std::uint32_t& generation) {
  generation = w.word[0];
  for (std::uint32_t x : w.word) {
    if (x != generation) return false;
  }
  for (std::uint8_t t : w.tail) {
    if (t != static_cast<std::uint8_t>(generation)) return false;
  }
  return true;
}

TEST(Mailbox, ReaderAtEveryStepOfAPostSeesAWholeValue) {
  Mailbox<Wide> box;
  std::uint32_t seen = 0;
  Wide out{};
  EXPECT_FALSE(box.take(out, seen));  // nothing posted yet
  box.post(make(1));
  ASSERT_TRUE(box.take(out, seen));
  std::uint32_t g = 0;
  ASSERT_TRUE(whole(out, g));
  EXPECT_EQ(g, 1U);
  for (std::uint32_t gen = 2; gen < 2 + 2 * (Mailbox<Wide>::kWords + 2); ++gen) {
    const std::size_t preempt_at = (gen - 2) / 2;  // every step, with both slot parities
    bool fired = false;
    box.post(make(gen), [&](std::size_t step) {
      if (step != preempt_at) return;
      fired = true;
      Wide mid{};
      std::uint32_t s = seen;
      // Nothing new is visible until the publication itself.
      EXPECT_FALSE(box.take(mid, s)) << "step " << step;
    });
    EXPECT_TRUE(fired);
    ASSERT_TRUE(box.take(out, seen));
    ASSERT_TRUE(whole(out, g)) << "generation " << gen;
    EXPECT_EQ(g, gen);
    EXPECT_FALSE(box.take(out, seen));  // taken once
  }
}

TEST(Mailbox, ReaderKeepsItsCopyWhenAPostInterruptsIt) {
  // A reader preempted by one post (the writer fills the other slot) still returns the
  // value it started with, whole; the next take returns the new one.
  Mailbox<Wide> box;
  std::uint32_t seen = 0;
  box.post(make(7));
  Wide out{};
  ASSERT_TRUE(box.take(out, seen));
  box.post(make(8));
  box.post(make(9), [&](std::size_t step) {
    if (step == 3) {
      Wide mid{};
      std::uint32_t s = seen;
      ASSERT_TRUE(box.take(mid, s));
      std::uint32_t g = 0;
      ASSERT_TRUE(whole(mid, g));
      EXPECT_EQ(g, 8U);
    }
  });
  ASSERT_TRUE(box.take(out, seen));
  std::uint32_t g = 0;
  ASSERT_TRUE(whole(out, g));
  EXPECT_EQ(g, 9U);
}

// Words that differ from each other and from post to post, so that a copy that drops,
// repeats or moves a word (the block copy's blocks and its tail) shows.
template <int N>
struct Words {
  std::uint32_t w[N];
};

template <int N>
void expect_every_word_in_place() {
  Mailbox<Words<N>> box;
  std::uint32_t seen = 0;
  for (std::uint32_t post = 1; post <= 3; ++post) {
    Words<N> in{};
    for (int k = 0; k < N; ++k) in.w[k] = post * 0x01000193U + static_cast<std::uint32_t>(k) * 0x9E3779B9U;
    if (post == 2) {
      box.post(in, [](std::size_t) {});  // the word-by-word post of the test hook
    } else {
      box.post(in);
    }
    Words<N> out{};
    ASSERT_TRUE(box.take(out, seen)) << N << " words, post " << post;
    for (int k = 0; k < N; ++k) EXPECT_EQ(out.w[k], in.w[k]) << N << " words, word " << k;
  }
}

TEST(Mailbox, EveryWordArrivesInItsPlaceForEverySize) {
  // Sizes around the 16-byte blocks: none, one, and several blocks, each with 0-3 words left.
  expect_every_word_in_place<1>();
  expect_every_word_in_place<3>();
  expect_every_word_in_place<4>();
  expect_every_word_in_place<5>();
  expect_every_word_in_place<7>();
  expect_every_word_in_place<8>();
  expect_every_word_in_place<14>();  // the leg sample
  expect_every_word_in_place<18>();  // the setpoint
  expect_every_word_in_place<19>();
}

TEST(Mailbox, SequenceCountsPosts) {
  Mailbox<std::uint32_t> box;
  for (std::uint32_t k = 1; k <= 1000; ++k) {
    box.post(k);
    EXPECT_EQ(box.sequence(), k);
  }
  std::uint32_t seen = 0, v = 0;
  ASSERT_TRUE(box.take(v, seen));
  EXPECT_EQ(v, 1000U);  // only the newest
}

}  // namespace
}  // namespace stewart::runtime
