// The browser HMI's server side, piece by piece: which files a path may name, which Host,
// Origin and token are let in, each request's checks (wrong types, NaN, unknown words, an
// unconfirmed arm), the poses the page's sliders may reach, and the server's queues: a tab
// that stops reading loses telemetry and keeps its connection, a tab that does not take
// even its replies is let go, and neither makes the server wait.
#include <gtest/gtest.h>
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <thread>

#include "hmi/hmi_motion.hpp"
#include "hmi/hmi_requests.hpp"
#include "hmi/hmi_server.hpp"
#include "hmi/hmi_tables.hpp"
#include "trajectory/trajectory.hpp"
#include "model/geometry.hpp"
#include "params/profile.hpp"

namespace stewart::hmi {
namespace {

TEST(HmiPaths, OnlyThePagesFoldersAndTheTwoLibraries) {
  const std::string w = "/w", v = "/v";
  EXPECT_EQ(resolve_path("/", w, v), "/w/index.html");
  EXPECT_EQ(resolve_path("/?token=abc", w, v), "/w/index.html");
  EXPECT_EQ(resolve_path("/js/main.js", w, v), "/w/js/main.js");
  EXPECT_EQ(resolve_path("/css/hmi.css", w, v), "/w/css/hmi.css");
  EXPECT_EQ(resolve_path("/vendor/three/build/three.module.js", w, v), "/v/three/build/three.module.js");
  EXPECT_EQ(resolve_path("/vendor/uplot/dist/uPlot.esm.js", w, v), "/v/uplot/dist/uPlot.esm.js");
  for (const char* bad : {"/../etc/passwd", "/js/../../etc/passwd", "/vendor/three/../../../etc/passwd",
                          "/vendor/other/x.js", "/package.json", "/node_modules/three/package.json", "/js//main.js",
                          "/js/.hidden", "/js/%2e%2e/x", "/js/a\\b.js", "/js/", "", "js/main.js", "/CSS/hmi.css"}) {
    EXPECT_EQ(resolve_path(bad, w, v), "") << bad;
  }
}

TEST(HmiPaths, ContentTypesTheBrowserRunsAsModules) {
  EXPECT_STREQ(content_type("/w/js/main.js"), "text/javascript; charset=utf-8");
  EXPECT_STREQ(content_type("/w/index.html"), "text/html; charset=utf-8");
  EXPECT_STREQ(content_type("/w/img/icon.svg"), "image/svg+xml");
  EXPECT_STREQ(content_type("/w/README"), "application/octet-stream");
}

TEST(HmiAccess, HostMustBeAnAddressAndOriginThisServer) {
  for (const char* ok : {"127.0.0.1:8080", "127.0.0.1", "localhost:8080", "192.168.1.20:80", "[::1]:8080"}) {
    EXPECT_TRUE(host_acceptable(ok)) << ok;
  }
  for (const char* bad : {"", "attacker.example", "attacker.example:8080", "127.0.0.1.nip.io:8080", "[::1",
                          "localhost.evil:80", "999.1.1.1:80"}) {
    EXPECT_FALSE(host_acceptable(bad)) << bad;
  }
  EXPECT_TRUE(origin_matches("http://127.0.0.1:8080", "127.0.0.1:8080"));
  EXPECT_FALSE(origin_matches("http://127.0.0.1:8081", "127.0.0.1:8080"));
  EXPECT_FALSE(origin_matches("https://127.0.0.1:8080", "127.0.0.1:8080"));
  EXPECT_FALSE(origin_matches("", "127.0.0.1:8080"));
  EXPECT_FALSE(origin_matches("null", "127.0.0.1:8080"));
  EXPECT_FALSE(origin_matches("http://", ""));
}

TEST(HmiAccess, TokenFromTheQueryOrTheCookieAndNothingElse) {
  const std::string t = make_token();
  ASSERT_EQ(t.size(), 32u);
  EXPECT_EQ(t.find_first_not_of("0123456789abcdef"), std::string::npos);
  EXPECT_NE(t, make_token());
  EXPECT_TRUE(token_ok("", "/", ""));  // loopback without a token
  EXPECT_TRUE(token_ok(t, "/?token=" + t, ""));
  EXPECT_TRUE(token_ok(t, "/js/main.js?a=1&token=" + t, ""));
  EXPECT_TRUE(token_ok(t, "/ws", "other=1; stewart_token=" + t));
  EXPECT_FALSE(token_ok(t, "/", ""));
  EXPECT_FALSE(token_ok(t, "/?token=" + t.substr(0, 31), ""));
  EXPECT_FALSE(token_ok(t, "/?token=" + t + "0", ""));
  EXPECT_FALSE(token_ok(t, "/?xtoken=" + t, ""));
  EXPECT_FALSE(token_ok(t, "/", "stewart_token=" + t.substr(1)));
  EXPECT_FALSE(token_ok(t, "/", "xstewart_token=" + t));
}

Request parse_ok(const std::string& text) {
  Request r;
  std::string error;
  EXPECT_TRUE(parse_request(text, r, error)) << text << ": " << error;
  return r;
}

std::string parse_error(const std::string& text) {
  Request r;
  std::string error;
  EXPECT_FALSE(parse_request(text, r, error)) << text;
  EXPECT_FALSE(error.empty()) << text;
  return error;
}

TEST(HmiRequests, TheGoodOnesWithTheirFields) {
  Request r = parse_ok(R"({"op":"goto","id":7,"pose":[0.01,0,0.32,0,0,0.1],"duration_s":2})");
  EXPECT_EQ(r.op, Op::go_to);
  EXPECT_EQ(r.id, 7);
  EXPECT_DOUBLE_EQ(r.pose(2), 0.32);
  EXPECT_DOUBLE_EQ(r.pose(5), 0.1);
  EXPECT_DOUBLE_EQ(r.duration_s, 2.0);
  EXPECT_EQ(parse_ok(R"({"op":"arm","confirmed":true})").op, Op::arm);
  EXPECT_EQ(parse_ok(R"({"op":"run","scenario":"sine-paper"})").scenario, control::Scenario::sine_paper);
  EXPECT_EQ(parse_ok(R"({"op":"select_controller","controller":"kinematic"})").controller,
            control::ControllerId::kinematic);
  EXPECT_EQ(parse_ok(R"({"op":"select_estimator","estimator":"complementary"})").estimator,
            estimation::EstimatorId::complementary);
  r = parse_ok(R"({"op":"param_set","name":"tracking_error_limit_m","value":0.02})");
  EXPECT_EQ(r.name, "tracking_error_limit_m");
  EXPECT_DOUBLE_EQ(r.value, 0.02);
  EXPECT_TRUE(parse_ok(R"({"op":"param_reset","all":true})").all);
  r = parse_ok(R"({"op":"replay","file":"stewart-20261215-101010.mcap","speed":2})");
  EXPECT_EQ(r.file, "stewart-20261215-101010.mcap");
  EXPECT_DOUBLE_EQ(r.speed, 2.0);
  EXPECT_EQ(parse_ok(R"({"op":"stream","csv":"t,x\n","smoothing":0.1})").csv, "t,x\n");
  EXPECT_TRUE(parse_ok(R"({"op":"take_control","force":true})").force);
  r = parse_ok(R"({"op":"workspace_slice","pose":[0,0,0.32,0,0,0],"axes":["roll","yaw"],"half":[0.3,1.5]})");
  EXPECT_EQ(r.op, Op::workspace_slice);
  EXPECT_EQ(r.axes[0], 3);
  EXPECT_EQ(r.axes[1], 5);
  EXPECT_DOUBLE_EQ(r.half[1], 1.5);
  EXPECT_EQ(parse_ok(R"({"op":"user_pose","pose":[0,0,0.32,0,0,0]})").op, Op::user_pose);
}

TEST(HmiRequests, MotionPlansAreParsedAndBadOnesRefusedInWords) {
  Request r = parse_ok(R"({"op":"motion_plan","source":"sea","hs_m":0.5,"tp_s":6,"duration_s":30,"spectrum":"pm"})");
  EXPECT_EQ(r.op, Op::motion_plan);
  EXPECT_DOUBLE_EQ(r.hs_m, 0.5);
  EXPECT_DOUBLE_EQ(r.duration_s, 30.0);
  EXPECT_EQ(r.spectrum, motion::WaveSpectrum::pierson_moskowitz);
  EXPECT_FALSE(needs_control(Op::motion_plan));  // nothing is sent
  r = parse_ok(R"({"op":"motion_plan","source":"earthquake","csv":"t,a\n","axis":"y","units":"m/s2"})");
  EXPECT_EQ(r.axis, 1);
  EXPECT_EQ(r.units, "m/s2");
  EXPECT_NE(parse_error(R"({"op":"motion_plan","source":"wind"})").find("earthquake, sea or vehicle"),
            std::string::npos);
  EXPECT_NE(parse_error(R"({"op":"motion_plan","source":"earthquake","csv":"","axis":"roll"})").find("x, y or z"),
            std::string::npos);
  EXPECT_NE(parse_error(R"({"op":"motion_plan","source":"vehicle"})").find("'csv'"), std::string::npos);
  EXPECT_EQ(parse_ok(R"({"op":"motion_plan","source":"vehicle","csv":"","washout":{"margin":0.3}})").washout["margin"],
            0.3);
  EXPECT_NE(parse_error(R"({"op":"motion_plan","source":"vehicle","csv":"","washout":[0.3]})").find("'washout'"),
            std::string::npos);
  EXPECT_NE(parse_error(R"({"op":"motion_plan","source":"sea","seed":1.5})").find("whole number"), std::string::npos);
  EXPECT_NE(parse_error(R"({"op":"motion_plan","source":"sea","spectrum":"JONSWAP"})").find("jonswap or pm"),
            std::string::npos);
  EXPECT_NE(parse_error(R"({"op":"motion_plan","source":"sea","duration_s":601})").find("at most 600"),
            std::string::npos);
}

// The fit itself, as the page gets it: a sea's trajectory the stream takes, its series decimated
// to at most kMotionSeriesPoints, and a record that is not one refused with its line.
TEST(HmiMotion, ASeaIsFittedAndABadRecordRefused) {
  Request r = parse_ok(R"({"op":"motion_plan","source":"sea","hs_m":1,"tp_s":7,"duration_s":30})");
  nlohmann::ordered_json plan;
  std::string text;
  ASSERT_TRUE(motion_plan_json(params::kDefault, r, plan, text)) << text;
  EXPECT_NE(text.find("every point accepted"), std::string::npos);
  EXPECT_TRUE(plan["summary"]["check"]["ok"].get<bool>());
  EXPECT_LE(plan["series"]["t"].size(), kMotionSeriesPoints);
  EXPECT_EQ(plan["series"]["t"].size(), plan["series"]["heave_done_m"].size());
  scenarios::Trajectory traj;
  scenarios::TrajectoryError err;
  ASSERT_TRUE(traj.parse(plan["trajectory"].get<std::string>(), 0.0, err)) << err.message;
  EXPECT_EQ(traj.rows(), plan["rows"].get<std::size_t>());
  r = parse_ok(R"({"op":"motion_plan","source":"vehicle","csv":"t,fx\n0,1\n"})");
  EXPECT_FALSE(motion_plan_json(params::kDefault, r, plan, text));
  EXPECT_NE(text.find("no column fy"), std::string::npos) << text;
}

// A vehicle's cues with the page's washout parameters: they reach the filter (a lower tilt
// limit tilts less), and one out of its sense is refused in the filter's words.
TEST(HmiMotion, TheWashoutParametersReachTheFilter) {
  std::string csv = "t,fx,fy,fz,wx,wy,wz\n";
  for (int k = 0; k < 400; ++k) csv += std::to_string(k * 0.01) + (k < 100 ? ",0" : ",2") + ",0,9.81,0,0,0\n";
  const auto fit = [&](const nlohmann::ordered_json& washout, nlohmann::ordered_json& plan, std::string& text) {
    nlohmann::ordered_json j{{"op", "motion_plan"}, {"source", "vehicle"}, {"csv", csv}, {"washout", washout}};
    return motion_plan_json(params::kDefault, parse_ok(j.dump()), plan, text);
  };
  const auto peak_pitch = [](const nlohmann::ordered_json& plan) {
    scenarios::Trajectory traj;
    scenarios::TrajectoryError err;
    EXPECT_TRUE(traj.parse(plan["trajectory"].get<std::string>(), 0.0, err)) << err.message;
    double peak = 0.0;
    for (double t = traj.start_s(); t <= traj.end_s(); t += 0.01) {
      peak = std::fmax(peak, std::fabs(traj.sample(t).q(model::idx::kPitch)));
    }
    return peak;
  };
  nlohmann::ordered_json plan;
  std::string text;
  ASSERT_TRUE(fit(nlohmann::ordered_json::object(), plan, text)) << text;
  const double free_tilt = peak_pitch(plan);
  ASSERT_TRUE(fit({{"tilt_max_deg", 1.0}}, plan, text)) << text;
  EXPECT_LE(peak_pitch(plan), 1.0 * model::kDegToRad + 1e-6);
  EXPECT_LT(peak_pitch(plan), 0.9 * free_tilt);
  EXPECT_FALSE(fit({{"margin", 5.0}}, plan, text));
  EXPECT_NE(text.find("margin"), std::string::npos) << text;
  EXPECT_FALSE(fit({{"tilt", 1.0}}, plan, text));
  EXPECT_NE(text.find("no washout parameter 'tilt'"), std::string::npos) << text;
}

TEST(HmiRequests, BadSlicesAreRefusedInWords) {
  const std::string pose = R"("pose":[0,0,0.32,0,0,0])";
  EXPECT_NE(parse_error(R"({"op":"workspace_slice",)" + pose + "}").find("'axes'"), std::string::npos);
  EXPECT_NE(parse_error(R"({"op":"workspace_slice",)" + pose + R"(,"axes":["x","w"]})").find("two of x"),
            std::string::npos);
  EXPECT_NE(parse_error(R"({"op":"workspace_slice",)" + pose + R"(,"axes":["x","x"]})").find("different"),
            std::string::npos);
  EXPECT_NE(parse_error(R"({"op":"workspace_slice",)" + pose + R"(,"axes":["x","y"],"half":[0.1,0.9]})").find("0.5 m"),
            std::string::npos);
  EXPECT_NE(
      parse_error(R"({"op":"workspace_slice",)" + pose + R"(,"axes":["x","y"],"half":[0.1,-1]})").find("more than 0"),
      std::string::npos);
  EXPECT_NE(parse_error(R"({"op":"workspace_slice","pose":[0,0,null,0,0,0],"axes":["x","y"]})").find("finite"),
            std::string::npos);
}

TEST(HmiRequests, BadOnesAreRefusedInWords) {
  EXPECT_EQ(parse_error("not json"), "not a JSON object");
  EXPECT_EQ(parse_error("[1,2]"), "not a JSON object");
  EXPECT_EQ(parse_error(R"({"id":1})"), "no 'op'");
  EXPECT_EQ(parse_error(R"({"op":3})"), "no 'op'");
  EXPECT_NE(parse_error(R"({"op":"explode"})").find("unknown op 'explode'"), std::string::npos);
  EXPECT_NE(parse_error(R"({"op":"arm"})").find("must confirm"), std::string::npos);
  EXPECT_NE(parse_error(R"({"op":"arm","confirmed":"yes"})").find("true or false"), std::string::npos);
  EXPECT_NE(parse_error(R"({"op":"calibrate","confirmed":false})").find("must confirm"), std::string::npos);
  EXPECT_NE(parse_error(R"({"op":"goto","pose":[0,0,0.32,0,0],"duration_s":1})").find("'pose'"), std::string::npos);
  EXPECT_NE(parse_error(R"({"op":"goto","pose":[0,0,"0.32",0,0,0],"duration_s":1})").find("six finite"),
            std::string::npos);
  EXPECT_NE(parse_error(R"({"op":"goto","pose":[0,0,0.32,0,0,0]})").find("'duration_s'"), std::string::npos);
  EXPECT_NE(parse_error(R"({"op":"goto","pose":[0,0,0.32,0,0,0],"duration_s":0})").find("more than 0"),
            std::string::npos);
  EXPECT_NE(parse_error(R"({"op":"goto","pose":[0,0,0.32,0,0,0],"duration_s":601})").find("600"), std::string::npos);
  // JSON has no NaN or infinity; a number too large for a double is refused (as text that is
  // not JSON), and so are the words a JavaScript page might send for them.
  parse_error(R"({"op":"goto","pose":[0,0,1e999,0,0,0],"duration_s":1})");
  parse_error(R"({"op":"param_set","name":"x","value":1e999})");
  parse_error(R"({"op":"param_set","name":"x","value":NaN})");
  EXPECT_NE(parse_error(R"({"op":"param_set","name":"x","value":"NaN"})").find("'value' must be a number"),
            std::string::npos);
  EXPECT_NE(parse_error(R"({"op":"param_set","name":"x","value":null})").find("'value'"), std::string::npos);
  EXPECT_NE(parse_error(R"({"op":"param_set","name":"x","id":"seven","value":1})").find("'id'"), std::string::npos);
  EXPECT_NE(parse_error(R"({"op":"run","scenario":"stream"})").find("unknown scenario"), std::string::npos);
  EXPECT_NE(parse_error(R"({"op":"run","scenario":"dance"})").find("unknown scenario"), std::string::npos);
  EXPECT_NE(parse_error(R"({"op":"select_controller","controller":"nope"})").find("fl-lqr, kinematic, pid"),
            std::string::npos);
  EXPECT_NE(parse_error(R"({"op":"select_estimator","estimator":"ukf"})").find("ekf, complementary"),
            std::string::npos);
  EXPECT_NE(parse_error(R"({"op":"select_estimator"})").find("'estimator'"), std::string::npos);
  EXPECT_NE(parse_error(R"({"op":"stream","csv":"t\n","smoothing":-1})").find(">= 0"), std::string::npos);
  EXPECT_NE(parse_error(R"({"op":"param_restore","backup":[1]})").find("'backup'"), std::string::npos);
  for (const char* f : {"../secret.mcap", "/etc/passwd", "a.mcap/x", ".hidden.mcap", "run.txt", "a b.mcap", ".mcap"}) {
    EXPECT_NE(parse_error(std::string(R"({"op":"replay","file":")") + f + "\"}").find("'file'"), std::string::npos)
        << f;
  }
  EXPECT_NE(parse_error(R"({"op":"replay","file":"a.mcap","speed":0})").find("0.1 to 20"), std::string::npos);
}

TEST(HmiRequests, WhatAWatchingTabMayDo) {
  // Watching, reading and stopping: yes. Moving or changing the platform: only in control.
  for (const Op op : {Op::alive, Op::disarm, Op::check_pose, Op::user_pose, Op::param_list, Op::param_backup,
                      Op::recordings, Op::replay, Op::take_control}) {
    EXPECT_FALSE(needs_control(op)) << to_string(op);
  }
  for (const Op op :
       {Op::arm, Op::hold, Op::clear, Op::go_to, Op::run, Op::stream, Op::select_controller, Op::select_estimator,
        Op::calibrate, Op::calibrate_save, Op::param_set, Op::param_save, Op::param_restore}) {
    EXPECT_TRUE(needs_control(op)) << to_string(op);
  }
}

class HmiGeometry : public ::testing::Test {
 protected:
  const params::Profile& profile = *params::find_profile("default");
  runtime::CommandLimits limits = runtime::make_command_limits(profile);
  model::Vec6 home = model::home_pose(profile.geometry);
};

TEST_F(HmiGeometry, EachAxisRangeIsTheLastPoseTheFirmwareAccepts) {
  for (int axis = 0; axis < 6; ++axis) {
    double lo = 0, hi = 0;
    axis_range(limits, home, axis, lo, hi);
    const double step = axis < 3 ? 1e-4 : 1.745e-4;
    EXPECT_LT(lo, home(axis)) << axis;
    EXPECT_GT(hi, home(axis)) << axis;
    for (const double end : {lo, hi}) {
      model::Vec6 q = home;
      q(axis) = end;
      EXPECT_EQ(runtime::check_pose(limits, q), protocol::NackReason::none) << axis;
      // One resolution step further out is refused: the range is the workspace's, not less.
      // With the joints checked no axis runs to the search's own reach.
      const double reach = axis < 3 ? kAxisReachM : kAxisReachRad;
      EXPECT_LT(std::fabs(end - home(axis)), reach - step) << axis;
      q(axis) = end + (end > home(axis) ? 1.01 : -1.01) * step;
      EXPECT_NE(runtime::check_pose(limits, q), protocol::NackReason::none) << axis;
    }
  }
}

TEST_F(HmiGeometry, PoseCheckGivesLegsAndTheReason) {
  auto j = pose_check_json(limits, home);
  EXPECT_TRUE(j["ok"].get<bool>());
  ASSERT_EQ(j["legs_m"].size(), 6u);
  for (const auto& inside : j["inside"]) EXPECT_TRUE(inside.get<bool>());
  EXPECT_EQ(j["finding"]["text"], "inside the workspace");
  EXPECT_EQ(j["joints"]["platform_deg"].size(), 6u);
  // A yaw of 1.55 rad: every leg inside, a platform joint past its tilt, said in words.
  model::Vec6 yawed = home;
  yawed(5) = 1.55;
  j = pose_check_json(limits, yawed);
  EXPECT_FALSE(j["ok"].get<bool>());
  EXPECT_EQ(j["reason"], "joint_out_of_range");
  EXPECT_EQ(j["finding"]["limit"], "platform_joint");
  EXPECT_NE(j["finding"]["text"].get<std::string>().find("platform joint of leg"), std::string::npos);
  for (const auto& inside : j["inside"]) EXPECT_TRUE(inside.get<bool>());
  model::Vec6 far = home;
  far(2) += 0.3;
  j = pose_check_json(limits, far);
  EXPECT_FALSE(j["ok"].get<bool>());
  EXPECT_TRUE(j.contains("reason"));
  EXPECT_FALSE(j["meaning"].get<std::string>().empty());
  bool some_outside = false;
  for (const auto& inside : j["inside"]) some_outside = some_outside || !inside.get<bool>();
  EXPECT_TRUE(some_outside);
  far(0) = std::numeric_limits<double>::quiet_NaN();
  j = pose_check_json(limits, far);
  EXPECT_FALSE(j["ok"].get<bool>());
  EXPECT_TRUE(j["legs_m"].empty());
}

// With the user's frames, the check judges where the platform would be: 200 mm higher in a
// work frame raised 200 mm is out of reach, and home is home 200 mm lower in it.
TEST_F(HmiGeometry, PoseCheckInTheUsersFrames) {
  model::FrameParams p;
  p.work_m[2] = 0.2;
  const model::UserFrames frames(p);
  EXPECT_FALSE(pose_check_json(limits, home, frames)["ok"].get<bool>());
  model::Vec6 lower = home;
  lower(2) -= 0.2;
  const auto j = pose_check_json(limits, lower, frames);
  EXPECT_TRUE(j["ok"].get<bool>());
  EXPECT_EQ(j["legs_m"], pose_check_json(limits, home)["legs_m"]);
}

// A slice in a work frame raised 200 mm, 200 mm lower, is the base frame's slice at home,
// cell for cell; and one turned a quarter about z is the same slice turned.
TEST_F(HmiGeometry, SlicesInTheUsersFrames) {
  station::SliceSpec base;
  base.centre = home;
  base.n = 41;
  const auto plain = station::workspace_slice_json(limits, base);
  station::SliceSpec raised = base;
  model::FrameParams p;
  p.work_m[2] = 0.2;
  raised.frames = model::UserFrames(p);
  raised.centre(2) -= 0.2;
  EXPECT_EQ(station::workspace_slice_json(limits, raised)["cells"], plain["cells"]);
  station::SliceSpec turned = base;
  model::FrameParams q;
  q.work_rad[2] = model::kPi / 2;
  turned.frames = model::UserFrames(q);
  turned.centre(5) -= model::kPi / 2;  // the platform's own yaw stays 0
  const auto cells = station::workspace_slice_json(limits, turned)["cells"];
  // Work-frame x is the base's y: cell (row b, column a) of the turned slice is cell
  // (row a, column n-1-b) of the plain one, to the joints' threefold symmetry's rounding.
  int differ = 0;
  for (int r = 0; r < base.n; ++r)
    for (int c = 0; c < base.n; ++c) differ += cells[r][c] != plain["cells"][c][base.n - 1 - r] ? 1 : 0;
  EXPECT_LT(differ, base.n * base.n / 100) << differ;
}

TEST(HmiTables, EveryFaultHasAMeaningAndEveryModeAName) {
  const auto t = protocol_tables_json();
  ASSERT_GE(t["faults"].size(), 10u);
  for (const auto& f : t["faults"]) {
    EXPECT_FALSE(f["name"].get<std::string>().empty());
    EXPECT_FALSE(f["meaning"].get<std::string>().empty()) << f["name"];
    EXPECT_FALSE(f["clear"].get<std::string>().empty()) << f["name"];
  }
  std::vector<std::string> modes;
  for (const auto& m : t["modes"]) modes.push_back(m.get<std::string>());
  EXPECT_EQ(modes, (std::vector<std::string>{"boot", "init", "idle", "run", "fault", "calibrate"}));
  EXPECT_TRUE(t["nack_reasons"].contains("outside_workspace"));
}

// ---- the server's queues, through a WebSocket client written here on bare sockets ----------

class RawTab {
 public:
  // Connects and upgrades; a small receive buffer so that a tab that stops reading is felt
  // by the server after tens of kilobytes, not megabytes.
  bool open(std::uint16_t port, int rcvbuf = 0) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    if (fd_ < 0) return false;
    if (rcvbuf > 0) ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) return false;
    const std::string host = "127.0.0.1:" + std::to_string(port);
    const std::string req = "GET /ws HTTP/1.1\r\nHost: " + host + "\r\nOrigin: http://" + host +
                            "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Version: 13\r\n"
                            "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n\r\n";
    if (::send(fd_, req.data(), req.size(), 0) != static_cast<ssize_t>(req.size())) return false;
    std::string head;
    char ch;
    while (head.find("\r\n\r\n") == std::string::npos && head.size() < 4096) {
      if (!wait_readable(2000) || ::recv(fd_, &ch, 1, 0) != 1) return false;
      head += ch;
    }
    return head.compare(0, 12, "HTTP/1.1 101") == 0;
  }
  ~RawTab() {
    if (fd_ >= 0) ::close(fd_);
  }

  // One unfragmented text message from the server (unmasked), or false on close/timeout.
  bool read_text(std::string& out, int timeout_ms = 2000) {
    unsigned char h[2];
    if (!read_exact(h, 2, timeout_ms)) return false;
    std::uint64_t n = h[1] & 0x7f;
    if (n == 126 || n == 127) {
      unsigned char ext[8];
      const int k = n == 126 ? 2 : 8;
      if (!read_exact(ext, k, timeout_ms)) return false;
      n = 0;
      for (int i = 0; i < k; ++i) n = (n << 8) | ext[i];
    }
    out.assign(n, '\0');
    return read_exact(reinterpret_cast<unsigned char*>(&out[0]), n, timeout_ms) && (h[0] & 0x0f) == 1;
  }

  // True when the server has closed the connection (a read returns end of file or reset).
  bool closed_by_server(int timeout_ms) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    char buf[65536];
    while (std::chrono::steady_clock::now() < end) {
      if (!wait_readable(100)) continue;
      const ssize_t r = ::recv(fd_, buf, sizeof buf, 0);
      if (r <= 0) return true;
    }
    return false;
  }

 private:
  bool wait_readable(int ms) {
    pollfd p{fd_, POLLIN, 0};
    return ::poll(&p, 1, ms) == 1;
  }
  bool read_exact(unsigned char* p, std::uint64_t n, int ms) {
    while (n > 0) {
      if (!wait_readable(ms)) return false;
      const ssize_t r = ::recv(fd_, p, n, 0);
      if (r <= 0) return false;
      p += r;
      n -= static_cast<std::uint64_t>(r);
    }
    return true;
  }
  int fd_ = -1;
};

bool wait_for(const std::function<bool()>& cond, int ms) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
  while (std::chrono::steady_clock::now() < end) {
    if (cond()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return cond();
}

class HmiServerQueues : public ::testing::Test {
 protected:
  void SetUp() override {
    HmiServerConfig c;
    c.listen = "127.0.0.1:0";
    c.web_root = STEWART_HMI_WEB_ROOT;
    c.vendor_root = std::string(STEWART_HMI_WEB_ROOT) + "/node_modules";
    std::string error;
    ASSERT_TRUE(server.start(c, error)) << error;
  }
  // The tabs the server has opened, by id, from its inbox.
  std::uint64_t next_opened() {
    HmiEvent e;
    std::uint64_t id = 0;
    wait_for(
        [&] {
          while (server.pop(e)) {
            if (e.kind == HmiEvent::Kind::opened) id = e.client;
          }
          return id != 0;
        },
        2000);
    return id;
  }
  HmiServer server;
};

TEST_F(HmiServerQueues, ATabThatReadsGetsEveryMessageInOrder) {
  RawTab tab;
  ASSERT_TRUE(tab.open(server.port()));
  const std::uint64_t id = next_opened();
  ASSERT_NE(id, 0u);
  for (int i = 0; i < 40; ++i) server.send(id, "{\"n\":" + std::to_string(i) + "}", true);
  for (int i = 0; i < 40; ++i) {
    std::string m;
    ASSERT_TRUE(tab.read_text(m)) << i;
    EXPECT_EQ(m, "{\"n\":" + std::to_string(i) + "}");
  }
  EXPECT_EQ(server.stats().dropped, 0u);
}

TEST_F(HmiServerQueues, ATabThatStopsReadingLosesTelemetryAndKeepsItsConnection) {
  RawTab slow, fast;
  ASSERT_TRUE(slow.open(server.port(), 4096));
  ASSERT_NE(next_opened(), 0u);
  ASSERT_TRUE(fast.open(server.port()));
  ASSERT_NE(next_opened(), 0u);
  const std::string frame(2000, 'x');  // about one telemetry message
  std::size_t got = 0;
  std::string m;
  // 20 s of telemetry at 100 Hz, sent as fast as the server takes it: the reading tab gets
  // what it reads, the other's queue fills and its frames are dropped, and nobody waits.
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 2000; ++i) {
    server.broadcast(frame, true);
    while (got < static_cast<std::size_t>(i) && fast.read_text(m, 1000)) ++got;
  }
  while (fast.read_text(m, 500)) ++got;
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(got, 2000u) << "the reading tab lost frames because of the slow one";
  EXPECT_GT(server.stats().dropped, 1000u);
  EXPECT_EQ(server.stats().clients, 2u);
  // Generous: the machine may be busy; a server that waited for the slow tab would take the
  // full 2000 x 1 s read timeout here.
  EXPECT_LT(elapsed_s, 30.0);
}

TEST_F(HmiServerQueues, ATabThatDoesNotTakeItsRepliesIsLetGo) {
  RawTab stuck;
  ASSERT_TRUE(stuck.open(server.port(), 4096));
  const std::uint64_t id = next_opened();
  ASSERT_NE(id, 0u);
  const std::string reply(2000, 'r');
  for (std::size_t i = 0; i < HmiServer::kQueueLimit + 200; ++i) server.send(id, reply, false);
  EXPECT_TRUE(wait_for([&] { return server.stats().clients == 0; }, 5000));
  EXPECT_TRUE(stuck.closed_by_server(5000));
  HmiEvent e;
  bool closed = false;
  while (server.pop(e)) closed = closed || (e.kind == HmiEvent::Kind::closed && e.client == id);
  EXPECT_TRUE(closed) << "the bridge is told the tab went";
}

}  // namespace
}  // namespace stewart::hmi
