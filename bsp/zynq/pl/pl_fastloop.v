// Part of the PL I/O block (pl_io.v, docs/pl_io.md): the 1 kHz fast loop in the fabric.
//
// The same step as firmware/fastloop (fast_loop.hpp's stages 1-6, step_impl.hpp), bit for
// bit: every signal in its format of fastloop/signals.hpp, every rounding and saturation
// where the C++ has its fx::convert, in the same order. The compiled-in part of the
// configuration comes from pl_fastloop_params.vh (generated from kFastConfig); the run-time
// tuning comes in on ports, as fast_step_built_in reads it from FastState::tune.
//
// One channel at a time through one multiplier (29 x 18 bits: two DSP48E1), as a
// sequence of one-operation states: each multiply has a clock of its own and its product
// a register, so no path holds more than one multiply or one wide add. A tick takes about
// 120 clocks (2.4 us at 50 MHz) of the 50,000 between two strobes. Pass 1 samples, adopts,
// interpolates and watches every channel; pass 2, once the tick's faults are known,
// controls every channel, as the C++ does in its last loop.
//
// A channel's state (ChannelState) is one 384-bit record in a six-word memory with one
// write port and no reset, which synthesis puts in distributed RAM: each pass loads the
// record into working registers, steps them, and stores them back. Reset and
// clear_fast_faults touch every channel at once, which a RAM cannot, so they are bits
// (`fresh`, `cleared`) that the next load of each channel applies.
//
// The ports are read while busy: the caller holds them from start to done (pl_io.v latches
// what the processor writes at the strobe).
`default_nettype none

module pl_fastloop (
    input  wire         clk,
    input  wire         rst_n,
    input  wire         start,          // one clock: step once
    input  wire         run,            // FastInputs::run
    input  wire         has_setpoint,   // FastInputs::has_setpoint
    input  wire         clear,          // clear_fast_faults before this step
    input  wire [95:0]  adc_code,       // 6 x 16 bits, channel i in bits 16i+15 .. 16i
    input  wire [167:0] sp_target,      // 6 x Position
    input  wire [167:0] sp_rate,        // 6 x Velocity
    input  wire [95:0]  sp_duty_ff,     // 6 x Duty
    input  wire [71:0]  cal_offset,     // 6 x AdcCode
    input  wire [107:0] cal_gain,       // 6 x CalGain
    input  wire [15:0]  position_alpha,
    input  wire [15:0]  velocity_alpha,
    input  wire [15:0]  kp,
    input  wire [15:0]  ki,
    input  wire [27:0]  hold_enter,
    input  wire [27:0]  hold_leave,
    input  wire [27:0]  soft_min,
    input  wire [27:0]  soft_max,
    input  wire [27:0]  tracking_limit,
    input  wire [15:0]  stall_duty,
    input  wire [15:0]  stall_duty_neg,
    input  wire [27:0]  stall_travel,
    input  wire [15:0]  tracking_ticks,
    output reg          busy,
    output reg          done,           // one clock, when every output below is this tick's
    output wire [95:0]  duty,           // FastOutputs, channel i in the i-th slot
    output wire [167:0] position,
    output wire [167:0] velocity,
    output wire [167:0] reference_out,
    output reg  [5:0]   invalid_code,
    output reg  [5:0]   open_pot,       // latched (FastState)
    output reg  [5:0]   tracking,       // latched
    output reg          stale_setpoint, // latched
    output reg  [5:0]   saturated,
    output reg  [5:0]   soft_limited,
    output reg  [5:0]   primed_out,
    output reg  [5:0]   holding_out
);
  // The tuning's reset values in it are pl_io.v's.
  /* verilator lint_off UNUSEDPARAM */
`include "pl_fastloop_params.vh"
  /* verilator lint_on UNUSEDPARAM */

  // ---------------------------------------------------------------- formats
  // Position, Velocity, Integ: 28-bit two's complement; Duty: 16. Sums are formed in 50
  // bits (every exact intermediate of the step fits 47), then rounded and saturated.
  function signed [49:0] sx28;
    input [27:0] x;
    sx28 = {{22{x[27]}}, x};
  endfunction
  function signed [49:0] sx16;
    input [15:0] x;
    sx16 = {{34{x[15]}}, x};
  endfunction
  function signed [49:0] sx48;
    input [47:0] x;
    sx48 = {{2{x[47]}}, x};
  endfunction
  function [27:0] sat28;  // o_mode::sat into 28 bits
    input signed [49:0] x;
    if (x > 50'sd134217727) sat28 = 28'h7FFFFFF;
    else if (x < -50'sd134217728) sat28 = 28'h8000000;
    else sat28 = x[27:0];
  endfunction
  function signed [49:0] sat29;  // into 29 bits (add_rounded's step), sign-extended
    input signed [49:0] x;
    if (x > 50'sd268435455) sat29 = 50'sd268435455;
    else if (x < -50'sd268435456) sat29 = -50'sd268435456;
    else sat29 = x;
  endfunction
  function [15:0] sat16;
    input signed [49:0] x;
    if (x > 50'sd32767) sat16 = 16'h7FFF;
    else if (x < -50'sd32768) sat16 = 16'h8000;
    else sat16 = x[15:0];
  endfunction
  // q_mode::rnd (nearest, ties up) off 16 bits: the filters' and the interpolation's step.
  function signed [49:0] rnd16;
    input signed [49:0] x;
    rnd16 = (x + 50'sd32768) >>> 16;
  endfunction
  // q_mode::rnd_conv (nearest, ties to even) off 17 bits: into Duty from 2^-32.
  function signed [49:0] rndconv17;
    input signed [49:0] x;
    rndconv17 = (x + 50'sd65535 + $signed({49'd0, x[17]})) >>> 17;
  endfunction
  function [27:0] abs28;  // abs_position: -x saturates
    input [27:0] x;
    abs28 = x[27] ? sat28(-sx28(x)) : x;
  endfunction
  function [27:0] clamp28;  // fx::clamp: hi first, then lo (lo wins an empty band)
    input [27:0] x;
    input [27:0] lo;
    input [27:0] hi;
    reg [27:0] y;
    begin
      y = x;
      if ($signed(y) > $signed(hi)) y = hi;
      if ($signed(y) < $signed(lo)) y = lo;
      clamp28 = y;
    end
  endfunction
  function [15:0] sat_inc16;
    input [15:0] n;
    sat_inc16 = n == 16'hFFFF ? n : n + 16'd1;
  endfunction

  localparam [15:0] OUT_MIN = 16'd0 - FL_DUTY_LIMIT;  // convert<Duty>(-duty_limit): 0 < limit < 1
  localparam [27:0] INTEG_MIN = {{1{OUT_MIN[15]}}, OUT_MIN, 11'd0};        // Duty into Integ
  localparam [27:0] INTEG_MAX = {{1{FL_DUTY_LIMIT[15]}}, FL_DUTY_LIMIT, 11'd0};

  // ---------------------------------------------------------------- state (FastState)
  // The record, lowest field first: position, position_prev, velocity, reference, ref_from,
  // ref_to, rate, stall_origin, integrator (28 bits each), duty_ff, duty (16), interp_tick
  // (4), invalid_ticks (8), tracking_ticks, stall_ticks (16), and pass 1's error and
  // soft-banded reference for pass 2 (28 each).
  localparam integer REC = 384;
  reg [REC-1:0] mem [0:5];
  reg [5:0]  fresh;    // not loaded since reset: load the initial record
  reg [5:0]  cleared;  // faults cleared since the last load: load with the counters zeroed
  reg [5:0]  primed;
  reg [5:0]  holding;
  reg [15:0] ticks_since_setpoint;

  // The channel being stepped.
  reg [27:0] c_pos, c_pos_prev, c_vel, c_refr, c_from, c_to, c_rate, c_org, c_integ, c_err, c_refc;
  reg [15:0] c_ff, c_duty, c_track, c_stall;
  reg [7:0]  c_invalid;
  reg [3:0]  c_interp;
  wire [REC-1:0] record = {c_refc, c_err, c_stall, c_track, c_invalid, c_interp, c_duty, c_ff,
                           c_integ, c_org, c_rate, c_to, c_from, c_refr, c_vel, c_pos_prev, c_pos};
  wire [REC-1:0] stored = mem[ch];
  // The initial state of a channel (initial_fast_state): zero but for interp_tick.
  localparam [REC-1:0] INITIAL = {{(REC - 288){1'b0}}, FL_INTERP_TICKS, {284{1'b0}}};
  wire [REC-1:0] loaded = fresh[ch] ? INITIAL
                        : (cleared[ch] ? {stored[REC-1:328], 40'd0, stored[287:0]} : stored);

  // The outputs, written as each channel's pass 2 ends.
  reg [15:0] out_duty [0:5];
  reg [27:0] out_pos  [0:5];
  reg [27:0] out_vel  [0:5];
  reg [27:0] out_ref  [0:5];
  reg [5:0]  invalid_w, saturated_w, soft_w, holding_w;

  genvar g;
  generate
    for (g = 0; g < 6; g = g + 1) begin : outs
      assign duty[16 * g +: 16] = out_duty[g];
      assign position[28 * g +: 28] = out_pos[g];
      assign velocity[28 * g +: 28] = out_vel[g];
      assign reference_out[28 * g +: 28] = out_ref[g];
    end
  endgenerate

  // ---------------------------------------------------------------- sequencer
  localparam [4:0] S_IDLE = 5'd0, S_BEGIN = 5'd1, S_LOAD1 = 5'd2, S_CAL = 5'd3, S_CAL2 = 5'd4,
                   S_PF = 5'd5, S_PF2 = 5'd6, S_DF = 5'd7, S_DF2 = 5'd8, S_VF = 5'd9,
                   S_VF2 = 5'd10, S_ADOPT = 5'd11, S_IP = 5'd12, S_IP2 = 5'd13, S_WD = 5'd14,
                   S_STORE1 = 5'd15, S_LOAD2 = 5'd16, S_C0 = 5'd17, S_C1 = 5'd18, S_C2 = 5'd19,
                   S_C3 = 5'd20, S_STORE2 = 5'd21, S_END = 5'd22;
  reg [4:0]  state;
  reg [2:0]  ch;
  reg        run_q, hs_q, clear_q;
  reg [27:0] stroke_q;
  reg [27:0] dv_q;
  reg [15:0] ff_q, lo_q, hi_q;
  reg        at_max_q, at_min_q, winding_q;

  wire       setpoint = run_q && hs_q;
  wire       last_ch = ch == 3'd5;
  wire       fault = open_pot != 6'd0 || tracking != 6'd0 || stale_setpoint;

  // The channel's inputs and tuning.
  wire [15:0] code = adc_code[16 * ch +: 16];
  wire [11:0] offset = cal_offset[12 * ch +: 12];
  wire [17:0] gain = cal_gain[18 * ch +: 18];
  wire        code_valid = code > {4'd0, FL_OPEN_LOW} && code < {4'd0, FL_OPEN_HIGH};
  wire [16:0] weight = FL_WEIGHTS[17 * c_interp +: 17];
  wire [7:0]  invalid_next = c_invalid == 8'hFF ? 8'hFF : c_invalid + 8'd1;

  // The one multiplier: a signed 29-bit operand times an unsigned 18-bit one, chosen by
  // the state that issues the product; the product is registered for the next state.
  reg  signed [28:0] mul_a;
  reg         [17:0] mul_b;
  reg  signed [47:0] prod_q;
  always @(*) begin
    mul_a = 29'sd0;
    mul_b = 18'd0;
    case (state)
      S_CAL: begin  // (code - offset) * gain
        mul_a = $signed({17'd0, code[11:0]}) - $signed({17'd0, offset});
        mul_b = gain;
      end
      S_PF: begin  // a_p * (stroke - p)
        mul_a = $signed({stroke_q[27], stroke_q}) - $signed({c_pos[27], c_pos});
        mul_b = {2'd0, position_alpha};
      end
      S_DF: begin  // (p - p_prev) * f_tick
        mul_a = $signed({c_pos[27], c_pos}) - $signed({c_pos_prev[27], c_pos_prev});
        mul_b = {7'd0, FL_TICK_RATE};
      end
      S_VF: begin  // a_v * (dv - v)
        mul_a = $signed({dv_q[27], dv_q}) - $signed({c_vel[27], c_vel});
        mul_b = {2'd0, velocity_alpha};
      end
      S_IP: begin  // (from - to) * w
        mul_a = $signed({c_from[27], c_from}) - $signed({c_to[27], c_to});
        mul_b = {1'd0, weight};
      end
      S_C0: begin  // kv * (rate - v)
        mul_a = $signed({c_rate[27], c_rate}) - $signed({c_vel[27], c_vel});
        mul_b = {2'd0, FL_KV};
      end
      S_C1: begin  // kp * e
        mul_a = $signed({c_err[27], c_err});
        mul_b = {2'd0, kp};
      end
      S_C2: begin  // ki * e
        mul_a = $signed({c_err[27], c_err});
        mul_b = {2'd0, ki};
      end
      default: ;
    endcase
  end
  always @(posedge clk) prod_q <= mul_a * $signed({1'b0, mul_b});
  wire signed [49:0] prod = sx48(prod_q);

  // Stage 6's watchdog, on the interpolated reference in the soft band.
  wire [27:0] refc = clamp28(c_refr, soft_min, soft_max);
  wire [27:0] err = sat28(sx28(refc) - sx28(c_pos));
  wire        far = $signed(abs28(err)) > $signed(tracking_limit);
  wire [15:0] track_next = far ? sat_inc16(c_track) : 16'd0;
  wire        err_pos = !err[27] && err != 28'd0;
  wire        pushing = ($signed(c_duty) >= $signed(stall_duty) && err_pos) ||
                        ($signed(c_duty) <= $signed(stall_duty_neg) && err[27]);
  wire        moved = $signed(abs28(sat28(sx28(c_pos) - sx28(c_org)))) >= $signed(stall_travel);
  wire        restart_push = c_stall == 16'd0 || moved;
  wire [15:0] stall_next = !pushing ? 16'd0 : (restart_push ? 16'd1 : sat_inc16(c_stall));
  wire        trip = track_next >= tracking_ticks || stall_next > tracking_ticks;

  // Stage 5's band for this tick's duty: slew, the duty limit, the soft stroke ends.
  reg [15:0] lo_c, hi_c;
  reg        at_max_c, at_min_c;
  always @(*) begin
    hi_c = sat16(sx16(c_duty) + sx16(FL_DUTY_SLEW));
    lo_c = sat16(sx16(c_duty) - sx16(FL_DUTY_SLEW));
    if ($signed(hi_c) > $signed(FL_DUTY_LIMIT)) hi_c = FL_DUTY_LIMIT;
    if ($signed(lo_c) < $signed(OUT_MIN)) lo_c = OUT_MIN;
    if ($signed(hi_c) < $signed(lo_c)) hi_c = lo_c;
    at_max_c = $signed(c_pos) >= $signed(soft_max);
    at_min_c = $signed(c_pos) <= $signed(soft_min);
    if (at_max_c && $signed(hi_c) > 16'sd0) begin
      hi_c = 16'd0;
      if ($signed(lo_c) > $signed(hi_c)) lo_c = hi_c;
    end
    if (at_min_c && $signed(lo_c) < 16'sd0) begin
      lo_c = 16'd0;
      if ($signed(hi_c) < $signed(lo_c)) hi_c = lo_c;
    end
  end
  // The held duty: zero, limited to the band (fx::clamp).
  wire [15:0] held = $signed(lo_c) > 16'sd0 ? lo_c : ($signed(hi_c) < 16'sd0 ? hi_c : 16'd0);
  wire        hold_next = c_rate == 28'd0 &&
                          $signed(abs28(c_err)) <= $signed(holding[ch] ? hold_leave : hold_enter);

  // The PI (fx::pi with clamping anti-windup): u = kp e + (i + ff).
  wire signed [49:0] u_unsat = prod + ((sx28(c_integ) + (sx16(ff_q) <<< 11)) <<< 6);
  wire        u_high = u_unsat > (sx16(hi_q) <<< 17);
  wire        u_low = u_unsat < (sx16(lo_q) <<< 17);
  wire [15:0] u = u_high ? hi_q : (u_low ? lo_q : sat16(rndconv17(u_unsat)));
  wire        e_pos = !c_err[27] && c_err != 28'd0;
  wire        winding = (u_high && e_pos) || (u_low && c_err[27]);
  // i += ki e, the step floored onto the integrator's grid, then kept in the output range.
  wire [27:0] integ_sum = sat28(sx28(c_integ) + sat29(prod >>> 13));
  wire [27:0] integ_next = clamp28(integ_sum, INTEG_MIN, INTEG_MAX);

  // The memory: one write port, read where the sequencer is.
  always @(posedge clk) begin
    if (state == S_STORE1 || state == S_STORE2) mem[ch] <= record;
  end

  integer i;
  always @(posedge clk) begin
    if (!rst_n) begin
      state <= S_IDLE;
      ch <= 3'd0;
      busy <= 1'b0;
      done <= 1'b0;
      run_q <= 1'b0;
      hs_q <= 1'b0;
      clear_q <= 1'b0;
      fresh <= 6'h3F;
      cleared <= 6'd0;
      primed <= 6'd0;
      holding <= 6'd0;
      ticks_since_setpoint <= 16'd0;
      open_pot <= 6'd0;
      tracking <= 6'd0;
      stale_setpoint <= 1'b0;
      invalid_code <= 6'd0;
      saturated <= 6'd0;
      soft_limited <= 6'd0;
      primed_out <= 6'd0;
      holding_out <= 6'd0;
      invalid_w <= 6'd0;
      saturated_w <= 6'd0;
      soft_w <= 6'd0;
      holding_w <= 6'd0;
      for (i = 0; i < 6; i = i + 1) begin
        out_duty[i] <= 16'd0;
        out_pos[i] <= 28'd0;
        out_vel[i] <= 28'd0;
        out_ref[i] <= 28'd0;
      end
    end else begin
      done <= 1'b0;
      case (state)
        S_IDLE: if (start) begin
          run_q <= run;
          hs_q <= has_setpoint;
          clear_q <= clear;
          busy <= 1'b1;
          state <= S_BEGIN;
        end
        S_BEGIN: begin  // clear_fast_faults, then stage 4's setpoint bookkeeping
          invalid_w <= 6'd0;
          saturated_w <= 6'd0;
          soft_w <= 6'd0;
          holding_w <= 6'd0;
          if (clear_q) begin
            open_pot <= 6'd0;
            tracking <= 6'd0;
            cleared <= 6'h3F;
          end
          if (setpoint) begin
            ticks_since_setpoint <= 16'd0;
            stale_setpoint <= stale_setpoint && !clear_q;
          end else if (run_q) begin
            ticks_since_setpoint <= sat_inc16(clear_q ? 16'd0 : ticks_since_setpoint);
            stale_setpoint <= (stale_setpoint && !clear_q) ||
                              sat_inc16(clear_q ? 16'd0 : ticks_since_setpoint) > FL_STALE_TICKS;
          end else begin
            if (clear_q) ticks_since_setpoint <= 16'd0;
            stale_setpoint <= stale_setpoint && !clear_q;
          end
          ch <= 3'd0;
          state <= S_LOAD1;
        end
        // ---- pass 1: stages 1-4 and 6
        S_LOAD1: begin
          {c_refc, c_err, c_stall, c_track, c_invalid, c_interp, c_duty, c_ff, c_integ, c_org,
           c_rate, c_to, c_from, c_refr, c_vel, c_pos_prev, c_pos} <= loaded;
          fresh[ch] <= 1'b0;
          cleared[ch] <= 1'b0;
          state <= S_CAL;
        end
        S_CAL: begin  // stage 1; the product of stage 2 is under way
          if (!code_valid) begin
            c_invalid <= invalid_next;
            invalid_w[ch] <= 1'b1;
            if (invalid_next >= FL_OPEN_POT_TICKS) open_pot[ch] <= 1'b1;
            state <= S_ADOPT;
          end else begin
            c_invalid <= 8'd0;
            state <= S_CAL2;
          end
        end
        S_CAL2: begin  // stroke = convert<Position>(product), rnd off 4 bits
          if (!primed[ch]) begin
            c_pos <= sat28((prod + 50'sd8) >>> 4);
            c_pos_prev <= sat28((prod + 50'sd8) >>> 4);
            c_vel <= 28'd0;
            c_refr <= sat28((prod + 50'sd8) >>> 4);
            primed[ch] <= 1'b1;
            state <= S_ADOPT;
          end else begin
            stroke_q <= sat28((prod + 50'sd8) >>> 4);
            state <= S_PF;
          end
        end
        S_PF: state <= S_PF2;
        S_PF2: begin
          c_pos_prev <= c_pos;
          c_pos <= sat28(sx28(c_pos) + sat29(rnd16(prod)));
          state <= S_DF;
        end
        S_DF: state <= S_DF2;
        S_DF2: begin  // convert<Velocity>, rnd off 3 bits
          dv_q <= sat28((prod + 50'sd4) >>> 3);
          state <= S_VF;
        end
        S_VF: state <= S_VF2;
        S_VF2: begin
          c_vel <= sat28(sx28(c_vel) + sat29(rnd16(prod)));
          state <= S_ADOPT;
        end
        S_ADOPT: begin
          if (setpoint) begin
            c_from <= c_refr;
            c_to <= sp_target[28 * ch +: 28];
            c_rate <= sp_rate[28 * ch +: 28];
            c_ff <= sp_duty_ff[16 * ch +: 16];
            c_interp <= 4'd1;  // adopted at 0, advanced in this same tick
          end else if (c_interp < FL_INTERP_TICKS) begin
            c_interp <= c_interp + 4'd1;
          end
          state <= S_IP;
        end
        S_IP: state <= S_IP2;
        S_IP2: begin  // to + round((from - to) w)
          c_refr <= sat28(sx28(c_to) + sat29(rnd16(prod)));
          state <= S_WD;
        end
        S_WD: begin
          c_err <= err;
          c_refc <= refc;
          if (run_q && primed[ch]) begin
            c_track <= track_next;
            c_stall <= stall_next;
            if (pushing && restart_push) c_org <= c_pos;
            if (trip) tracking[ch] <= 1'b1;
          end
          state <= S_STORE1;
        end
        S_STORE1: begin
          ch <= last_ch ? 3'd0 : ch + 3'd1;
          state <= last_ch ? S_LOAD2 : S_LOAD1;
        end
        // ---- pass 2: stage 5, now that the tick's faults are known
        S_LOAD2: begin
          {c_refc, c_err, c_stall, c_track, c_invalid, c_interp, c_duty, c_ff, c_integ, c_org,
           c_rate, c_to, c_from, c_refr, c_vel, c_pos_prev, c_pos} <= stored;
          state <= S_C0;
        end
        S_C0: begin
          if (!run_q || fault || !primed[ch]) begin  // follow_leg
            c_refr <= c_pos;
            c_from <= c_pos;
            c_to <= c_pos;
            c_interp <= FL_INTERP_TICKS;
            c_rate <= 28'd0;
            c_ff <= 16'd0;
            c_duty <= 16'd0;
            c_integ <= 28'd0;
            c_track <= 16'd0;
            c_stall <= 16'd0;
            holding[ch] <= 1'b0;
            c_refc <= c_pos;  // the reference output of a channel that follows its leg
            state <= S_STORE2;
          end else begin
            holding[ch] <= hold_next;
            holding_w[ch] <= hold_next;
            state <= S_C1;
          end
        end
        S_C1: begin  // ff = convert<Duty>(duty_ff + kv (rate - v)); the band
          if (holding[ch]) begin
            c_duty <= held;
            state <= S_STORE2;
          end else begin
            ff_q <= sat16(rndconv17((sx16(c_ff) <<< 17) + prod));
            lo_q <= lo_c;
            hi_q <= hi_c;
            at_max_q <= at_max_c;
            at_min_q <= at_min_c;
            state <= S_C2;
          end
        end
        S_C2: begin  // the PI's output
          c_duty <= u;
          winding_q <= winding;
          if (u_high || u_low) saturated_w[ch] <= 1'b1;
          if ((at_max_q && u_high && hi_q == 16'd0) || (at_min_q && u_low && lo_q == 16'd0))
            soft_w[ch] <= 1'b1;
          state <= S_C3;
        end
        S_C3: begin  // the integrator, unless it would wind
          if (!winding_q) c_integ <= integ_next;
          state <= S_STORE2;
        end
        S_STORE2: begin
          out_duty[ch] <= c_duty;
          out_pos[ch] <= c_pos;
          out_vel[ch] <= c_vel;
          out_ref[ch] <= c_refc;
          ch <= last_ch ? 3'd0 : ch + 3'd1;
          state <= last_ch ? S_END : S_LOAD2;
        end
        default: begin  // S_END
          if (!run_q) ticks_since_setpoint <= 16'd0;
          invalid_code <= invalid_w;
          saturated <= saturated_w;
          soft_limited <= soft_w;
          holding_out <= holding_w;
          primed_out <= primed;
          busy <= 1'b0;
          done <= 1'b1;
          state <= S_IDLE;
        end
      endcase
    end
  end
endmodule

`default_nettype wire
