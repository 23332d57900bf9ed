// The two-slot parameter store (runtime/slot_store.hpp) on a simulated NOR flash: erase to
// 0xFF, program that can only clear bits, each operation busy for a while, and a power cut
// after any number of operations (the last one possibly half done). Whatever the cut, the
// next boot loads either the set before the save or the one being saved, never nothing.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "protocol/crc32.hpp"
#include "runtime/slot_store.hpp"
#include "support/sim_flash.hpp"

namespace stewart::runtime {
namespace {

using test::kSector;
using test::SimFlash;
constexpr SlotLayout kLayout = test::kSimFlashLayout;

std::vector<std::uint8_t> image(std::uint8_t fill, std::size_t n = 520) {
  std::vector<std::uint8_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint8_t>(fill + i * 7);
  return v;
}

// Runs a save to its end (or `limit` polls); returns the last progress.
SlotStore::Progress save(SlotStore& s, SimFlash& f, const std::vector<std::uint8_t>& img, int limit = 10000) {
  if (!s.begin_save(img.data(), img.size())) return SlotStore::Progress::failed;
  SlotStore::Progress p = SlotStore::Progress::busy;
  for (int k = 0; k < limit && p == SlotStore::Progress::busy; ++k) p = s.poll(f);
  return p;
}

std::vector<std::uint8_t> load(SimFlash& f, SlotLoad& r) {
  SlotStore s(kLayout);
  const std::uint8_t* image = nullptr;
  std::size_t n = 0;
  r = s.load(f, image, n);
  EXPECT_EQ(image == nullptr, n == 0);
  return image == nullptr ? std::vector<std::uint8_t>() : std::vector<std::uint8_t>(image, image + n);
}

SlotLoad reload(SlotStore& s, SimFlash& f) {
  const std::uint8_t* image = nullptr;
  std::size_t n = 0;
  return s.load(f, image, n);
}

TEST(SlotStore, ABlankFlashIsEmptyAndASaveComesBack) {
  SimFlash f;
  SlotLoad r;
  EXPECT_TRUE(load(f, r).empty());
  EXPECT_EQ(r, SlotLoad::empty);
  SlotStore s(kLayout);
  ASSERT_EQ(reload(s, f), SlotLoad::empty);
  EXPECT_EQ(s.newest_slot(), -1);
  const auto a = image(1);
  EXPECT_EQ(save(s, f, a), SlotStore::Progress::done);
  EXPECT_EQ(s.poll(f), SlotStore::Progress::idle);
  EXPECT_EQ(load(f, r), a);
  EXPECT_EQ(r, SlotLoad::ok);
  EXPECT_EQ(s.newest_slot(), 0);
  EXPECT_EQ(s.newest_sequence(), 1U);
}

TEST(SlotStore, SavesAlternateAndTheLaterSequenceWins) {
  SimFlash f;
  SlotStore s(kLayout);
  for (int k = 0; k < 5; ++k) {
    const auto img = image(static_cast<std::uint8_t>(10 * k), 300 + 50 * static_cast<std::size_t>(k));
    ASSERT_EQ(save(s, f, img), SlotStore::Progress::done) << k;
    EXPECT_EQ(s.newest_slot(), k % 2) << k;
    EXPECT_EQ(s.newest_sequence(), static_cast<std::uint32_t>(k + 1));
    SlotLoad r;
    EXPECT_EQ(load(f, r), img) << k;
    // A store started fresh (a reboot) carries on where the last one was.
    SlotStore again(kLayout);
    ASSERT_EQ(reload(again, f), SlotLoad::ok);
    EXPECT_EQ(again.newest_slot(), s.newest_slot());
  }
}

TEST(SlotStore, APowerCutAnywhereInASaveLeavesTheOldOrTheNewSet) {
  // Count the operations of one save.
  SimFlash probe;
  SlotStore ps(kLayout);
  ASSERT_EQ(save(ps, probe, image(1)), SlotStore::Progress::done);
  const int before = probe.ops;
  ASSERT_EQ(save(ps, probe, image(2)), SlotStore::Progress::done);
  const int per_save = probe.ops - before;
  EXPECT_EQ(per_save, 1 + 3);  // the erase and three pages of a 536-byte slot

  for (int cut = 0; cut <= per_save; ++cut) {
    for (bool half : {false, true}) {
      SimFlash f;
      SlotStore s(kLayout);
      const auto old_set = image(3);
      const auto new_set = image(4);
      ASSERT_EQ(save(s, f, image(9)), SlotStore::Progress::done);  // slot 0
      ASSERT_EQ(save(s, f, old_set), SlotStore::Progress::done);   // slot 1: newest
      f.cut_after = f.ops + cut;
      f.cut_half = half;
      save(s, f, new_set);  // whatever the board believed, the power went
      f.cut_after = -1;
      SlotLoad r;
      const auto got = load(f, r);
      ASSERT_EQ(r, SlotLoad::ok) << "cut " << cut << (half ? " half" : "");
      if (cut == per_save) {  // every operation done (no later one to cut in half)
        EXPECT_EQ(got, new_set) << "cut " << cut;
      } else {
        EXPECT_EQ(got, old_set) << "cut " << cut << (half ? " half" : "");
      }
      // And the store goes on: the next save completes and is the one loaded.
      SlotStore after(kLayout);
      ASSERT_EQ(reload(after, f), SlotLoad::ok);
      const auto third = image(5);
      ASSERT_EQ(save(after, f, third), SlotStore::Progress::done);
      EXPECT_EQ(load(f, r), third);
    }
  }
}

TEST(SlotStore, AFirstSaveCutShortLoadsNothingAndSaysWhy) {
  for (bool half : {false, true}) {
    SimFlash f;
    SlotStore s(kLayout);
    f.cut_after = 2;  // the erase and one page
    f.cut_half = half;
    save(s, f, image(1));
    SlotLoad r;
    EXPECT_TRUE(load(f, r).empty());
    EXPECT_EQ(r, SlotLoad::corrupt);  // written, not valid: the defaults, and a counter
  }
}

TEST(SlotStore, TheSequenceMayWrap) {
  SimFlash f;
  SlotStore s(kLayout);
  ASSERT_EQ(save(s, f, image(1)), SlotStore::Progress::done);
  // Rewrite slot 0 with sequence 0xFFFFFFFF (its CRC recomputed), then save once more: the
  // new slot has sequence 0 and must win.
  std::uint8_t* p = f.mem.data() + kLayout.slot_address[0];
  p[4] = p[5] = p[6] = p[7] = 0xFF;
  const std::uint32_t len = p[8] | (p[9] << 8);
  protocol::Crc32 crc;
  crc.add(p, SlotStore::kHeader + len);
  const std::uint32_t c = crc.value();
  for (int i = 0; i < 4; ++i)
    p[SlotStore::kHeader + len + static_cast<std::uint32_t>(i)] = static_cast<std::uint8_t>(c >> (8 * i));
  SlotStore s2(kLayout);
  ASSERT_EQ(reload(s2, f), SlotLoad::ok);
  EXPECT_EQ(s2.newest_sequence(), 0xFFFFFFFFU);
  const auto b = image(2);
  ASSERT_EQ(save(s2, f, b), SlotStore::Progress::done);
  EXPECT_EQ(s2.newest_sequence(), 0U);
  SlotLoad r;
  EXPECT_EQ(load(f, r), b);
}

TEST(SlotStore, ADamagedNewestSlotFallsBackToTheOther) {
  SimFlash f;
  SlotStore s(kLayout);
  const auto a = image(1), b = image(2);
  ASSERT_EQ(save(s, f, a), SlotStore::Progress::done);
  ASSERT_EQ(save(s, f, b), SlotStore::Progress::done);
  f.mem[kLayout.slot_address[1] + 100] ^= 0x04;  // a bit flipped in the newest
  SlotLoad r;
  EXPECT_EQ(load(f, r), a);
  EXPECT_EQ(r, SlotLoad::ok);
  f.mem[kLayout.slot_address[0] + 30] ^= 0x80;  // and in the other
  EXPECT_TRUE(load(f, r).empty());
  EXPECT_EQ(r, SlotLoad::corrupt);
}

TEST(SlotStore, FlashErrorsFailTheSaveAndKeepTheNewestSet) {
  SimFlash f;
  SlotStore s(kLayout);
  const auto a = image(1);
  ASSERT_EQ(save(s, f, a), SlotStore::Progress::done);
  f.fail_program = true;
  EXPECT_EQ(save(s, f, image(2)), SlotStore::Progress::failed);
  EXPECT_FALSE(s.saving());
  EXPECT_EQ(s.newest_slot(), 0);
  f.fail_program = false;
  f.fail_busy = true;
  EXPECT_EQ(save(s, f, image(3)), SlotStore::Progress::failed);
  f.fail_busy = false;
  // A byte that does not program: the read-back finds it.
  f.stuck_address = kLayout.slot_address[1] + 200;
  EXPECT_EQ(save(s, f, image(4)), SlotStore::Progress::failed);
  f.stuck_address = 0xFFFFFFFFU;
  SlotLoad r;
  EXPECT_EQ(load(f, r), a);
  f.fail_reads = true;
  EXPECT_TRUE(load(f, r).empty());
  EXPECT_EQ(r, SlotLoad::flash_error);
}

TEST(SlotStore, RefusesASecondSaveOrAnImageThatDoesNotFit) {
  SimFlash f;
  SlotStore s(kLayout);
  const auto a = image(1);
  ASSERT_TRUE(s.begin_save(a.data(), a.size()));
  EXPECT_TRUE(s.saving());
  EXPECT_FALSE(s.begin_save(a.data(), a.size()));
  while (s.poll(f) == SlotStore::Progress::busy) {
  }
  const auto big = image(1, ParamStore::kImageMax + 1);
  EXPECT_FALSE(s.begin_save(big.data(), big.size()));
  EXPECT_FALSE(s.begin_save(nullptr, 10));
  EXPECT_FALSE(s.begin_save(a.data(), 0));
}

}  // namespace
}  // namespace stewart::runtime
