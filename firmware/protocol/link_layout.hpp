// The link's messages, declared once: every message type with its code and what it does,
// every body as its fields in wire order, and every nack reason with its meaning. From these
// lists come the MsgType and NackReason enums and their names (link_messages.hpp), every
// message's size, the layout's writer and reader (link_wire.hpp) against which a test checks
// the firmware's encoders and decoders byte for byte (tests/protocol/link_layout_test.cpp),
// the host's meanings of the nack reasons (station/link/link_session.cpp) and the message
// tables of docs/protocol.md (`stewart_docs protocol`, checked for staleness by a test).
//
// A body lists members of the message's struct (link_messages.hpp); each travels as its C++
// type says (link_wire.hpp): uint8_t/char u8, uint16_t u16, int16_t i16, uint32_t u32,
// uint64_t u64, float f32, double f64, an enum as its underlying type, an array element by
// element, a struct as its own field list. Little endian throughout.
//
// To add a message: a line in STEWART_LINK_COMMANDS or STEWART_LINK_REPORTS, its body here,
// its fields in the struct, its encoder and decoder in link_messages.cpp (the test says
// where they disagree with the body), then `make docs`.
#pragma once

// ---- bodies: F(member, "what it is, its unit") -------------------------------------------

#define STEWART_BODY_NONE(F)
#define STEWART_BODY_GOTO_POSE(F)        \
  F(pose, "x y z m, roll pitch yaw rad") \
  F(duration_ms, "the move's time, at rest at both ends")
#define STEWART_BODY_STREAM_POINT(F)     \
  F(t_ms, "since the stream started")    \
  F(pose, "x y z m, roll pitch yaw rad") \
  F(rate, "m/s and Euler rates rad/s")   \
  F(accel, "the rates' derivatives")
#define STEWART_BODY_OFFBOARD_LEGS(F)                                                           \
  F(frame_ms, "the time_ms of the telemetry frame this answers: later than the last one taken") \
  F(legs_m, "leg length targets, m")                                                            \
  F(leg_rate, "the legs' rates there, m/s")                                                     \
  F(duty_ff, "duty feed-forward per leg, -1..1")
#define STEWART_BODY_OFFBOARD_POSE(F)                                                           \
  F(frame_ms, "the time_ms of the telemetry frame this answers: later than the last one taken") \
  F(pose, "x y z m, roll pitch yaw rad")                                                        \
  F(rate, "m/s and Euler rates rad/s")                                                          \
  F(force_n, "leg force feed-forward, N (as telemetry's force_n)")
#define STEWART_BODY_RUN_SCENARIO(F) F(scenario, "0 hold, 1 step, 2 sine, 3 sine-paper")
#define STEWART_BODY_SELECT_CONTROLLER(F) F(controller, "a controller id, as controllers.md lists them")
#define STEWART_BODY_SELECT_ESTIMATOR(F) F(estimator, "an estimator id, as estimators.md lists them")
#define STEWART_BODY_PARAM_LIST(F)     \
  F(param_first, "index in the table") \
  F(param_count, "1-6")
#define STEWART_BODY_PARAM_GET(F) F(param_id, "")
#define STEWART_BODY_PARAM_SET(F) \
  F(param_id, "")                 \
  F(param_value, "")
#define STEWART_BODY_PARAM_RESET(F) F(param_id, "or 0xFFFF for every parameter")
#define STEWART_BODY_CALIBRATE(F) \
  F(calibrate_flags, "bit 0: save what a passed calibration finds; the other bits must be 0, else nack bad_argument")
#define STEWART_BODY_TAKE_CONTROL(F) \
  F(take_over,                       \
    "1: from the program that has it (the operator confirmed); 0: only if no program has it; else bad_argument")
#define STEWART_BODY_PROVISION_KEY(F) \
  F(key_id, "")                       \
  F(key, "the signing key")           \
  F(salt, "random, fresh at every provisioning: the boot sessions derive from it")
#define STEWART_BODY_ACK(F)                      \
  F(command, "the type of the command answered") \
  F(command_seq, "its seq")                      \
  F(session, "this boot's session, 0 without a key")
#define STEWART_BODY_NACK(F)                     \
  F(command, "the type of the command answered") \
  F(command_seq, "its seq")                      \
  F(reason, "the nack reason, below")            \
  F(session, "this boot's session, 0 without a key")
#define STEWART_BODY_TELEMETRY(F)                                                                                     \
  F(time_ms, "since boot, in ticks")                                                                                  \
  F(mode, "0 boot, 1 init, 2 idle, 3 run, 4 fault, 5 calibrate")                                                      \
  F(controller, "a controller id, as controllers.md lists them")                                                      \
  F(estimator, "an estimator id, as estimators.md lists them")                                                        \
  F(scenario, "0 hold, 1 step, 2 sine, 3 sine-paper, 4 stream, 5 offboard")                                           \
  F(faults, "fault bits, faults.md")                                                                                  \
  F(estimate, "the estimated state: pose in m and rad, then its rates")                                               \
  F(reference, "the reference state, likewise")                                                                       \
  F(legs_m, "measured, filtered leg lengths")                                                                         \
  F(duty_q15, "the duties applied")                                                                                   \
  F(force_n, "commanded leg forces, 0 for the kinematic baseline")                                                    \
  F(counters, "counters since boot, faults.md")                                                                       \
  F(fast_last_ns, "")                                                                                                 \
  F(fast_max_ns, "")                                                                                                  \
  F(slow_last_ns, "")                                                                                                 \
  F(slow_max_ns, "")                                                                                                  \
  F(link_flags,                                                                                                       \
    "bit 0 a key is provisioned, bit 1 running --insecure, bit 2 the link-loss stop is under way, bit 3 this boot's " \
    "session is stored: signed commands are taken")                                                                   \
  F(link_loss_ms, "time_ms when the last link-loss stop began, 0 never")                                              \
  F(heartbeat_age_ms, "since the last valid heartbeat, 0xFFFFFFFF none yet")                                          \
  F(param_load, "the image read at boot: 0 ok, 1 missing, 2 corrupt, 3 inconsistent")                                 \
  F(params_unsaved, "1: a value changed since the last save or load")                                                 \
  F(param_seq, "sequence number of the image last loaded or saved")                                                   \
  F(cal_phase, "of the last calibration since boot, below")                                                           \
  F(cal_reason, "")                                                                                                   \
  F(cal_stopped, "bit i: leg i has found its stop in the current direction")                                          \
  F(cal_result, "per leg")                                                                                            \
  F(cal_retracted, "the codes found at each end, 0 not yet")                                                          \
  F(cal_extended, "")                                                                                                 \
  F(session, "this boot's session, 0 without a key")                                                                  \
  F(offboard_frame_ms, "the frame_ms of the offboard setpoint last applied, 0 none since arming")                     \
  F(offboard_arrival_ms, "from that frame to the tick its setpoint arrived: the link and the host's part")            \
  F(offboard_latency_ms, "from that frame to the tick the fast loop took its setpoint: the whole round trip")

#define STEWART_FIELDS_PARAM_ENTRY(F)                              \
  F(id, "")                                                        \
  F(type, "0 integer, 1 real")                                     \
  F(modes, "a bit per mode in which it may change; 0 compiled in") \
  F(value, "")                                                     \
  F(default_value, "")                                             \
  F(min, "")                                                       \
  F(max, "")                                                       \
  F(modified, "value differs from the default")                    \
  F(name, "NUL-padded")                                            \
  F(unit, "NUL-padded")
#define STEWART_BODY_PARAM_PAGE(F)             \
  F(command_seq, "the param_list it answers")  \
  F(total, "rows in the table")                \
  F(first, "index of entry 0")                 \
  F(count, "valid entries; the rest are zero") \
  F(entry, "")
#define STEWART_BODY_PARAM_VALUE(F)        \
  F(command_seq, "the command it answers") \
  F(id, "")                                \
  F(value, "")                             \
  F(modified, "value differs from the default")
#define STEWART_FIELDS_TIMING_FIELD(F) \
  F(count, "samples since boot")       \
  F(max_ns, "")                        \
  F(bucket, "on a 1-2-5 series of microseconds")
#define STEWART_BODY_FRAMES(F) \
  F(time_ms, "since boot")     \
  F(frames,                    \
    "work frame in the base, tool frame in the platform (x y z m, roll pitch yaw rad), pivot in the platform (m)")
#define STEWART_BODY_TIMING(F)                                                                \
  F(time_ms, "since boot")                                                                    \
  F(tick_measured, "1: the board measures how late its tick wakes; 0: tick_late is all zero") \
  F(tick_late, "how late the tick woke")                                                      \
  F(slow_run, "the slow step's run time")

// ---- messages -----------------------------------------------------------------------------
// Host -> firmware, each a Command: X(name, code, body, "what it does")
#define STEWART_LINK_COMMANDS(X)                                                                                       \
  X(arm, 0x01, STEWART_BODY_NONE, "IDLE -> RUN, holding the current estimate")                                         \
  X(disarm, 0x02, STEWART_BODY_NONE, "RUN -> IDLE; stops a calibration (CALIBRATE -> INIT)")                           \
  X(hold, 0x03, STEWART_BODY_NONE, "hold the current reference pose")                                                  \
  X(goto_pose, 0x04, STEWART_BODY_GOTO_POSE, "move to a pose in a given time")                                         \
  X(stream_point, 0x05, STEWART_BODY_STREAM_POINT, "append a point to the streamed trajectory")                        \
  X(run_scenario, 0x06, STEWART_BODY_RUN_SCENARIO, "start a built-in scenario")                                        \
  X(select_controller, 0x07, STEWART_BODY_SELECT_CONTROLLER, "IDLE only")                                              \
  X(clear_fault, 0x08, STEWART_BODY_NONE, "clear the latched faults whose condition has gone")                         \
  X(select_estimator, 0x09, STEWART_BODY_SELECT_ESTIMATOR, "IDLE (or INIT) only: the estimator starts again, in INIT") \
  X(offboard_legs, 0x0A, STEWART_BODY_OFFBOARD_LEGS,                                                                   \
    "RUN: the host's own controller commands the legs (offboard control, below); hold, goto, a stream or a scenario "  \
    "gives the platform back to its controller")                                                                       \
  X(offboard_pose, 0x0B, STEWART_BODY_OFFBOARD_POSE,                                                                   \
    "RUN: the host's own controller commands a pose, its rate and the legs' force feed-forward (offboard control)")    \
  X(param_list, 0x10, STEWART_BODY_PARAM_LIST,                                                                         \
    "one page of the parameter table: answered by a param_page, then the ack")                                         \
  X(param_get, 0x11, STEWART_BODY_PARAM_GET, "one parameter's value: answered by a param_value, then the ack")         \
  X(param_set, 0x12, STEWART_BODY_PARAM_SET,                                                                           \
    "change one parameter, judged like every command: on success a param_value (the value it now has), then the ack")  \
  X(param_save, 0x13, STEWART_BODY_NONE,                                                                               \
    "persist the current values: the ack (or nack storage_failed) comes once the board's shell has written the image") \
  X(param_reset, 0x14, STEWART_BODY_PARAM_RESET, "back to the default (not saved)")                                    \
  X(heartbeat, 0x15, STEWART_BODY_NONE,                                                                                \
    "the host is there; while running or calibrating, none for link_loss_timeout_ms stops the platform (below)")       \
  X(calibrate, 0x16, STEWART_BODY_CALIBRATE, "IDLE -> CALIBRATE: find every pot's end codes (below)")                  \
  X(take_control, 0x30, STEWART_BODY_TAKE_CONTROL,                                                                     \
    "be the program in control of a shared session (stewartctl serve, below): nack not_in_control when another has "   \
    "it and take_over is 0. A platform's own link has one program, always in control: it acks")                        \
  X(release_control, 0x31, STEWART_BODY_NONE,                                                                          \
    "no longer be the program in control of a shared session (nack not_in_control when it was not); a platform acks")  \
  X(provision_key, 0x20, STEWART_BODY_PROVISION_KEY,                                                                   \
    "unsigned; taken only on a local line (the Zynq's serial link; the twin when it listens on loopback) while the "   \
    "platform has no key, answered once the key is stored; nack key_present when it has one, nack not_local on a "     \
    "network link. A taken provisioning counts as an accepted command, so a network shell answers its sender")

// Firmware -> host: X(name, code, struct, body, "when it is sent")
#define STEWART_LINK_REPORTS(X)                                                                                        \
  X(ack, 0x80, Reply, STEWART_BODY_ACK, "the command was taken")                                                       \
  X(nack, 0x81, Reply, STEWART_BODY_NACK, "the command was refused and changed nothing")                               \
  X(telemetry, 0x90, Telemetry, STEWART_BODY_TELEMETRY, "after every slow step (100 Hz)")                              \
  X(param_page, 0x93, ParamPage, STEWART_BODY_PARAM_PAGE, "answers param_list, before its ack")                        \
  X(param_value, 0x94, ParamValue, STEWART_BODY_PARAM_VALUE, "answers param_get and param_set, before the ack")        \
  X(timing, 0x95, Timing, STEWART_BODY_TIMING,                                                                         \
    "once a second (every 100th slow step): two histograms (runtime/timing_histogram.hpp), bucket 0 below 1 us, "      \
    "bucket k from the bound of k-1 to 1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000, 20000, 50000 us, " \
    "bucket 15 from 50 ms up")                                                                                         \
  X(frames, 0x96, Frames, STEWART_BODY_FRAMES,                                                                         \
    "every tenth slow step (10 Hz), never with timing: the user's frames (frames.md), which change only when not "     \
    "moving")

// ---- nack reasons: X(name, code, "what it means to the operator") ---------------------------
// The words are constant strings in flash that the station shows to operators (meaning());
// the firmware sends only the code. "could not" in controller_not_ready is English, not an
// exception: nothing here throws.
#define STEWART_NACK_REASONS(X)                                                                                      \
  X(none, 0, "accepted")                                                                                             \
  X(bad_length, 1, "the message has the wrong length for its type")                                                  \
  X(unknown_type, 2, "the platform does not know this command")                                                      \
  X(bad_version, 3, "the platform speaks another link version")                                                      \
  X(not_finite, 4, "a value is not a finite number")                                                                 \
  X(outside_workspace, 5, "the pose is outside the workspace")                                                       \
  X(leg_out_of_range, 6, "a leg would leave its stroke (less the soft-limit margin)")                                \
  X(too_fast, 7, "a leg would move faster than its actuator can: give it more time")                                 \
  X(wrong_mode, 8, "not allowed in the current mode")                                                                \
  X(queue_full, 9, "the stream queue is full")                                                                       \
  X(not_in_order, 10, "a stream point not later than the one before, or an offboard setpoint not for a later frame") \
  X(bad_argument, 11, "an unknown scenario, controller or estimator, or a duration that is not positive")            \
  X(faulted, 12, "a fault is latched: clear it first")                                                               \
  X(fault_persists, 13, "the fault's condition is still present")                                                    \
  X(unknown_param, 14, "no parameter has this id")                                                                   \
  X(out_of_range, 15, "the value is outside the parameter's range")                                                  \
  X(inconsistent, 16, "the value would break a rule across parameters (docs/parameters.md)")                         \
  X(storage_failed, 17, "the platform could not store its parameters")                                               \
  X(busy, 18, "a save is still being written")                                                                       \
  X(read_only, 19, "this parameter is compiled into the firmware")                                                   \
  X(unsigned_command, 20, "the command is not signed and the platform wants signatures")                             \
  X(no_key, 21, "the platform has no key yet: provision one over a local line")                                      \
  X(unknown_key, 22, "signed with another key id than the platform's")                                               \
  X(bad_sender, 23, "a sender id the platform does not take")                                                        \
  X(bad_signature, 24, "the signature does not match: not the platform's key")                                       \
  X(replayed, 25, "a stamp not above this sender's last: another program with the same sender id?")                  \
  X(stale, 26, "the stamp is too far behind the platform's clock")                                                   \
  X(link_lost, 27, "refused during the link-loss stop (disarm is accepted)")                                         \
  X(key_present, 28, "the platform already has a key")                                                               \
  X(not_local, 29, "keys are provisioned over a local line only")                                                    \
  X(other_session, 30, "signed for another boot of the platform (a recorded or replayed command)")                   \
  X(session_unsaved, 31, "the platform has not stored this boot's session yet (its parameter store failed?)")        \
  X(controller_not_ready, 32,                                                                                        \
    "the controller is still designing its gains from new parameters (a few steps), or could not: set others")       \
  X(late, 33, "an offboard setpoint for a frame older than offboard_max_age_ms, or from the platform's future")      \
  X(too_strong, 34, "a duty feed-forward outside -1..1, or a force beyond the actuator's")                           \
  X(not_in_control, 35,                                                                                              \
    "another program (or an HMI tab) has control of the shared session: take_control with take_over takes it")       \
  X(joint_out_of_range, 36, "a universal or spherical joint would tilt past its limit")                              \
  X(pending, 0xFF, "pending")
