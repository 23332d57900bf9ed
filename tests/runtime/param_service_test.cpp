// The parameters as the link sees them (runtime/param_service.hpp) and the save in flight
// (runtime/save_request.hpp).
#include <gtest/gtest.h>

#include <string>

#include "params/param_table.hpp"
#include "runtime/param_service.hpp"
#include "runtime/save_request.hpp"

namespace stewart::runtime {
namespace {

using protocol::MsgType;
using protocol::NackReason;

const params::ParamInfo& row_named(const char* name) {
  for (std::size_t i = 0; i < params::kParamCount; ++i) {
    if (std::string(params::kParamTable[i].name) == name) return params::kParamTable[i];
  }
  ADD_FAILURE() << "no parameter " << name;
  return params::kParamTable[0];
}

TEST(ParamService, OnlyAnAcceptedChangeIsUnsavedAndALoadOrSaveClearsIt) {
  ParamService p(params::kDefault);
  KeyRecord key;
  EXPECT_EQ(p.load(nullptr, 0, key), ImageLoad::missing);
  EXPECT_FALSE(p.unsaved());
  const params::ParamInfo& loss = row_named("link_loss_timeout_ms");
  // Refused: out of range, and in a mode the row does not allow. Nothing changes.
  EXPECT_EQ(p.set(loss.id, loss.max + 1.0, params::kInIdle), NackReason::out_of_range);
  EXPECT_FALSE(p.unsaved());
  EXPECT_EQ(p.set(999, 1.0, params::kInIdle), NackReason::unknown_param);
  EXPECT_FALSE(p.unsaved());
  EXPECT_EQ(p.set(loss.id, loss.min, params::kInIdle), NackReason::none);
  EXPECT_TRUE(p.unsaved());
  EXPECT_EQ(loss.get(p.values()), loss.min);
  p.saved(7);
  EXPECT_FALSE(p.unsaved());
  EXPECT_EQ(p.seq(), 7U);
  EXPECT_EQ(p.reset(loss.id, params::kInIdle), NackReason::none);
  EXPECT_TRUE(p.unsaved());
  p.load_defaults(ImageLoad::corrupt);
  EXPECT_FALSE(p.unsaved());
  EXPECT_EQ(p.load_result(), ImageLoad::corrupt);
  // "ok" is no reason for having no image.
  p.load_defaults(ImageLoad::ok);
  EXPECT_EQ(p.load_result(), ImageLoad::missing);
}

TEST(ParamService, PagesAreCheckedAndCarryTheRowsAsked) {
  protocol::Command c = protocol::make_command(MsgType::param_list);
  c.param_count = 0;
  EXPECT_EQ(ParamService::check_list(c), NackReason::bad_argument);
  c.param_count = protocol::kParamPageEntries + 1;
  EXPECT_EQ(ParamService::check_list(c), NackReason::bad_argument);
  c.param_count = 2;
  c.param_first = static_cast<std::uint16_t>(params::kParamCount);
  EXPECT_EQ(ParamService::check_list(c), NackReason::bad_argument);
  // The last row alone: a page of one entry, however many were asked.
  c.param_first = static_cast<std::uint16_t>(params::kParamCount - 1);
  c.param_count = protocol::kParamPageEntries;
  c.seq = 41;
  EXPECT_EQ(ParamService::check_list(c), NackReason::none);
  ParamService p(params::kDefault);
  std::uint8_t out[protocol::kParamPageSize];
  ASSERT_EQ(p.encode_page(c, 9, out, sizeof out), protocol::kParamPageSize);
  protocol::ParamPage page{};
  ASSERT_EQ(protocol::decode_param_page(out, sizeof out, page), protocol::LinkDecode::ok);
  EXPECT_EQ(page.seq, 9U);
  EXPECT_EQ(page.command_seq, 41U);
  EXPECT_EQ(page.count, 1U);
  EXPECT_EQ(page.total, params::kParamCount);
  EXPECT_STREQ(page.entry[0].name, params::kParamTable[params::kParamCount - 1].name);
  EXPECT_EQ(p.encode_page(c, 9, out, sizeof out - 1), 0U);
}

TEST(SaveRequest, TheNewestImageIsWrittenAndTheWaitingCommandIsAnswered) {
  ParamStore store(params::kDefault);
  KeyRecord key;
  SaveRequest s;
  std::size_t n = 99;
  EXPECT_EQ(s.image(n), nullptr);
  EXPECT_EQ(n, 0U);
  EXPECT_FALSE(s.finish().was_pending);  // a write that nobody asked for answers nothing
  ASSERT_TRUE(s.request(store, key, 3, true, MsgType::param_save, 12));
  // A newer request (no command of its own) replaces the image; the command still waits.
  ASSERT_TRUE(s.request(store, key, 4, false, MsgType::param_save, 0));
  ASSERT_NE(s.image(n), nullptr);
  EXPECT_GT(n, 0U);
  const SaveRequest::Finished f = s.finish();
  EXPECT_TRUE(f.was_pending);
  EXPECT_TRUE(f.answer);
  EXPECT_EQ(f.command_seq, 12U);
  EXPECT_EQ(f.seq, 4U);
  EXPECT_FALSE(s.pending());
  // The next write answers nobody.
  ASSERT_TRUE(s.request(store, key, 5, false, MsgType::param_save, 0));
  EXPECT_FALSE(s.finish().answer);
}

}  // namespace
}  // namespace stewart::runtime
