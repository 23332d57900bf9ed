// Part of the PL I/O block (pl_io.v, docs/pl_io.md): the registers of the fabric fast
// loop (pl_fastloop.v) at offsets 0x100-0x27F, and its step on every strobe.
//
// The processor's side is the firmware's mailboxes in registers: it writes a setpoint
// (targets, rates, duty feed-forwards) and posts it with FL_CONTROL.POST; it writes a
// tuning and commits it with FL_CONTROL.TUNE. Both are copied into the step's own copy at
// the next strobe, whole, so a write under way never reaches the step half done (the
// Tuning and Setpoint mailboxes of firmware/runtime do the same between two C++ steps).
// The step runs on every strobe, whichever source drives the PWM, so the filters are
// primed and the reference follows the legs when the firmware hands the drives over.
`default_nettype none

module pl_io_fastloop (
    input  wire         clk,
    input  wire         rst_n,
    // Register writes (pl_io.v's one word per clock), whole words only.
    input  wire         wr_en,
    input  wire [11:0]  wr_addr,
    input  wire [31:0]  wr_data,
    input  wire [3:0]   wr_strb,
    input  wire [11:0]  rd_addr,
    output reg  [31:0]  rd_data,
    // The strobe (the codes below are latched at its clock) and the six codes.
    input  wire         strobe,
    input  wire [71:0]  codes,
    output wire         fabric_drives,  // FL_CONTROL.FABRIC: these duties drive the PWM
    output wire [95:0]  duty,
    output wire         done            // one clock: this strobe's step is complete
);
  // Only the tuning's reset values are used here.
  /* verilator lint_off UNUSEDPARAM */
  `include "pl_fastloop_params.vh"
  /* verilator lint_on UNUSEDPARAM */

  localparam [11:0] A_FL_CONTROL = 12'h100, A_FL_STEPS = 12'h104, A_FL_LATENCY = 12'h108,
                    A_FL_FLAGS0 = 12'h10C, A_FL_FLAGS1 = 12'h110, A_FL_TARGET0 = 12'h120,
                    A_FL_RATE0 = 12'h140, A_FL_DUTY_FF0 = 12'h160, A_FL_CAL_OFFSET0 = 12'h180,
                    A_FL_CAL_GAIN0 = 12'h1A0, A_FL_POSITION_ALPHA = 12'h1C0,
                    A_FL_VELOCITY_ALPHA = 12'h1C4, A_FL_KP = 12'h1C8, A_FL_KI = 12'h1CC,
                    A_FL_HOLD_ENTER = 12'h1D0, A_FL_HOLD_LEAVE = 12'h1D4, A_FL_SOFT_MIN = 12'h1D8,
                    A_FL_SOFT_MAX = 12'h1DC, A_FL_TRACKING_LIMIT = 12'h1E0,
                    A_FL_STALL_DUTY = 12'h1E4, A_FL_STALL_DUTY_NEG = 12'h1E8,
                    A_FL_STALL_TRAVEL = 12'h1EC, A_FL_TRACKING_TICKS = 12'h1F0,
                    A_FL_OUT_DUTY0 = 12'h200, A_FL_OUT_POSITION0 = 12'h220,
                    A_FL_OUT_VELOCITY0 = 12'h240, A_FL_OUT_REFERENCE0 = 12'h260;
  // FL_CONTROL bits.
  localparam integer C_FABRIC = 0;  // RW: the fabric's duties drive the PWM (else DUTY0-5)
  localparam integer C_RUN = 1;     // RW: FastInputs::run
  localparam integer C_CLEAR = 2;   // W1: clear the latched faults before the next step; reads 1 until done
  localparam integer C_POST = 3;    // W1: the setpoint is adopted at the next strobe; reads 1 until then
  localparam integer C_TUNE = 4;    // W1: the tuning is taken at the next strobe; reads 1 until then

  wire whole = wr_en && wr_strb == 4'hF;

  // ---------------------------------------------------------------- the processor's copy
  reg        fabric, run, clear_pending, post_pending, tune_pending;
  reg [27:0] w_target [0:5];
  reg [27:0] w_rate   [0:5];
  reg [15:0] w_ff     [0:5];
  reg [11:0] w_offset [0:5];
  reg [17:0] w_gain   [0:5];
  reg [15:0] w_pos_alpha, w_vel_alpha, w_kp, w_ki, w_stall_duty, w_stall_duty_neg, w_tracking_ticks;
  reg [27:0] w_hold_enter, w_hold_leave, w_soft_min, w_soft_max, w_tracking_limit, w_stall_travel;

  // ---------------------------------------------------------------- the step's copy
  reg [167:0] s_target, s_rate;
  reg [95:0]  s_ff;
  reg [71:0]  s_offset;
  reg [107:0] s_gain;
  reg [15:0]  s_pos_alpha, s_vel_alpha, s_kp, s_ki, s_stall_duty, s_stall_duty_neg, s_tracking_ticks;
  reg [27:0]  s_hold_enter, s_hold_leave, s_soft_min, s_soft_max, s_tracking_limit, s_stall_travel;
  reg         start, start_run, start_setpoint, start_clear;
  reg [31:0]  steps;
  reg [15:0]  since_strobe, latency;

  /* verilator lint_off UNUSEDSIGNAL */
  wire        busy;  // the step is under way (done ends it)
  /* verilator lint_on UNUSEDSIGNAL */
  wire [167:0] position, velocity, reference;
  wire [5:0]  invalid_code, open_pot, tracking, saturated, soft_limited, primed, holding;
  wire        stale_setpoint;

  assign fabric_drives = fabric;

  integer i;
  always @(posedge clk) begin
    if (!rst_n) begin
      fabric <= 1'b0;
      run <= 1'b0;
      clear_pending <= 1'b0;
      post_pending <= 1'b0;
      tune_pending <= 1'b0;
      w_pos_alpha <= FL_POSITION_ALPHA;
      w_vel_alpha <= FL_VELOCITY_ALPHA;
      w_kp <= FL_KP;
      w_ki <= FL_KI;
      w_hold_enter <= FL_HOLD_ENTER;
      w_hold_leave <= FL_HOLD_LEAVE;
      w_soft_min <= FL_SOFT_MIN;
      w_soft_max <= FL_SOFT_MAX;
      w_tracking_limit <= FL_TRACKING_LIMIT;
      w_stall_duty <= FL_STALL_DUTY;
      w_stall_duty_neg <= FL_STALL_DUTY_NEG;
      w_stall_travel <= FL_STALL_TRAVEL;
      w_tracking_ticks <= FL_TRACKING_TICKS;
      s_pos_alpha <= FL_POSITION_ALPHA;
      s_vel_alpha <= FL_VELOCITY_ALPHA;
      s_kp <= FL_KP;
      s_ki <= FL_KI;
      s_hold_enter <= FL_HOLD_ENTER;
      s_hold_leave <= FL_HOLD_LEAVE;
      s_soft_min <= FL_SOFT_MIN;
      s_soft_max <= FL_SOFT_MAX;
      s_tracking_limit <= FL_TRACKING_LIMIT;
      s_stall_duty <= FL_STALL_DUTY;
      s_stall_duty_neg <= FL_STALL_DUTY_NEG;
      s_stall_travel <= FL_STALL_TRAVEL;
      s_tracking_ticks <= FL_TRACKING_TICKS;
      s_offset <= {FL_CAL_OFFSET_5, FL_CAL_OFFSET_4, FL_CAL_OFFSET_3, FL_CAL_OFFSET_2,
                   FL_CAL_OFFSET_1, FL_CAL_OFFSET_0};
      s_gain <= {FL_CAL_GAIN_5, FL_CAL_GAIN_4, FL_CAL_GAIN_3, FL_CAL_GAIN_2, FL_CAL_GAIN_1,
                 FL_CAL_GAIN_0};
      w_offset[0] <= FL_CAL_OFFSET_0;
      w_offset[1] <= FL_CAL_OFFSET_1;
      w_offset[2] <= FL_CAL_OFFSET_2;
      w_offset[3] <= FL_CAL_OFFSET_3;
      w_offset[4] <= FL_CAL_OFFSET_4;
      w_offset[5] <= FL_CAL_OFFSET_5;
      w_gain[0] <= FL_CAL_GAIN_0;
      w_gain[1] <= FL_CAL_GAIN_1;
      w_gain[2] <= FL_CAL_GAIN_2;
      w_gain[3] <= FL_CAL_GAIN_3;
      w_gain[4] <= FL_CAL_GAIN_4;
      w_gain[5] <= FL_CAL_GAIN_5;
      for (i = 0; i < 6; i = i + 1) begin
        w_target[i] <= 28'd0;
        w_rate[i] <= 28'd0;
        w_ff[i] <= 16'd0;
      end
      s_target <= 168'd0;
      s_rate <= 168'd0;
      s_ff <= 96'd0;
      start <= 1'b0;
      start_run <= 1'b0;
      start_setpoint <= 1'b0;
      start_clear <= 1'b0;
      steps <= 32'd0;
      since_strobe <= 16'd0;
      latency <= 16'd0;
    end else begin
      // The step starts the clock after the strobe, on the codes latched at it, with what
      // was posted, committed and requested before it.
      start <= strobe;
      if (strobe) begin
        start_run <= run;
        start_setpoint <= post_pending;
        start_clear <= clear_pending;
        post_pending <= 1'b0;
        tune_pending <= 1'b0;
        clear_pending <= 1'b0;
        if (post_pending) begin
          for (i = 0; i < 6; i = i + 1) begin
            s_target[28 * i +: 28] <= w_target[i];
            s_rate[28 * i +: 28] <= w_rate[i];
            s_ff[16 * i +: 16] <= w_ff[i];
          end
        end
        if (tune_pending) begin
          for (i = 0; i < 6; i = i + 1) begin
            s_offset[12 * i +: 12] <= w_offset[i];
            s_gain[18 * i +: 18] <= w_gain[i];
          end
          s_pos_alpha <= w_pos_alpha;
          s_vel_alpha <= w_vel_alpha;
          s_kp <= w_kp;
          s_ki <= w_ki;
          s_hold_enter <= w_hold_enter;
          s_hold_leave <= w_hold_leave;
          s_soft_min <= w_soft_min;
          s_soft_max <= w_soft_max;
          s_tracking_limit <= w_tracking_limit;
          s_stall_duty <= w_stall_duty;
          s_stall_duty_neg <= w_stall_duty_neg;
          s_stall_travel <= w_stall_travel;
          s_tracking_ticks <= w_tracking_ticks;
        end
      end
      since_strobe <= strobe ? 16'd0 : (since_strobe == 16'hFFFF ? since_strobe : since_strobe + 16'd1);
      if (done) begin
        steps <= steps + 32'd1;
        latency <= since_strobe + 16'd1;
      end
      // A request written in the strobe's own clock is for the next strobe.
      if (whole && wr_addr == A_FL_CONTROL) begin
        fabric <= wr_data[C_FABRIC];
        run <= wr_data[C_RUN];
        if (wr_data[C_CLEAR]) clear_pending <= 1'b1;
        if (wr_data[C_POST]) post_pending <= 1'b1;
        if (wr_data[C_TUNE]) tune_pending <= 1'b1;
      end
      if (whole) begin
        for (i = 0; i < 6; i = i + 1) begin
          if (wr_addr == A_FL_TARGET0 + {i[9:0], 2'b00}) w_target[i] <= wr_data[27:0];
          if (wr_addr == A_FL_RATE0 + {i[9:0], 2'b00}) w_rate[i] <= wr_data[27:0];
          if (wr_addr == A_FL_DUTY_FF0 + {i[9:0], 2'b00}) w_ff[i] <= wr_data[15:0];
          if (wr_addr == A_FL_CAL_OFFSET0 + {i[9:0], 2'b00}) w_offset[i] <= wr_data[11:0];
          if (wr_addr == A_FL_CAL_GAIN0 + {i[9:0], 2'b00}) w_gain[i] <= wr_data[17:0];
        end
        case (wr_addr)
          A_FL_POSITION_ALPHA: w_pos_alpha <= wr_data[15:0];
          A_FL_VELOCITY_ALPHA: w_vel_alpha <= wr_data[15:0];
          A_FL_KP: w_kp <= wr_data[15:0];
          A_FL_KI: w_ki <= wr_data[15:0];
          A_FL_HOLD_ENTER: w_hold_enter <= wr_data[27:0];
          A_FL_HOLD_LEAVE: w_hold_leave <= wr_data[27:0];
          A_FL_SOFT_MIN: w_soft_min <= wr_data[27:0];
          A_FL_SOFT_MAX: w_soft_max <= wr_data[27:0];
          A_FL_TRACKING_LIMIT: w_tracking_limit <= wr_data[27:0];
          A_FL_STALL_DUTY: w_stall_duty <= wr_data[15:0];
          A_FL_STALL_DUTY_NEG: w_stall_duty_neg <= wr_data[15:0];
          A_FL_STALL_TRAVEL: w_stall_travel <= wr_data[27:0];
          A_FL_TRACKING_TICKS: w_tracking_ticks <= wr_data[15:0];
          default: ;
        endcase
      end
    end
  end

  // ---------------------------------------------------------------- reads
  function [31:0] sx28;
    input [27:0] x;
    sx28 = {{4{x[27]}}, x};
  endfunction
  function [31:0] sx16;
    input [15:0] x;
    sx16 = {{16{x[15]}}, x};
  endfunction

  reg [2:0] k;
  reg       in_six;
  always @(*) begin
    // Which of six consecutive words a block-of-six address is.
    k = rd_addr[4:2] < 3'd6 ? rd_addr[4:2] : 3'd0;
    in_six = rd_addr[4:2] < 3'd6;
    rd_data = 32'd0;
    case ({rd_addr[11:5], 5'd0})
      A_FL_TARGET0: if (in_six) rd_data = sx28(w_target[k]);
      A_FL_RATE0: if (in_six) rd_data = sx28(w_rate[k]);
      A_FL_DUTY_FF0: if (in_six) rd_data = sx16(w_ff[k]);
      A_FL_CAL_OFFSET0: if (in_six) rd_data = {20'd0, w_offset[k]};
      A_FL_CAL_GAIN0: if (in_six) rd_data = {14'd0, w_gain[k]};
      A_FL_OUT_DUTY0: if (in_six) rd_data = sx16(duty[16 * k +: 16]);
      A_FL_OUT_POSITION0: if (in_six) rd_data = sx28(position[28 * k +: 28]);
      A_FL_OUT_VELOCITY0: if (in_six) rd_data = sx28(velocity[28 * k +: 28]);
      A_FL_OUT_REFERENCE0: if (in_six) rd_data = sx28(reference[28 * k +: 28]);
      default: begin
        case (rd_addr)
          A_FL_CONTROL: rd_data = {27'd0, tune_pending, post_pending, clear_pending, run, fabric};
          A_FL_STEPS: rd_data = steps;
          A_FL_LATENCY: rd_data = {16'd0, latency};
          A_FL_FLAGS0: rd_data = {7'd0, stale_setpoint, 2'd0, tracking, 2'd0, open_pot, 2'd0, invalid_code};
          A_FL_FLAGS1: rd_data = {2'd0, holding, 2'd0, primed, 2'd0, soft_limited, 2'd0, saturated};
          A_FL_POSITION_ALPHA: rd_data = {16'd0, w_pos_alpha};
          A_FL_VELOCITY_ALPHA: rd_data = {16'd0, w_vel_alpha};
          A_FL_KP: rd_data = {16'd0, w_kp};
          A_FL_KI: rd_data = {16'd0, w_ki};
          A_FL_HOLD_ENTER: rd_data = sx28(w_hold_enter);
          A_FL_HOLD_LEAVE: rd_data = sx28(w_hold_leave);
          A_FL_SOFT_MIN: rd_data = sx28(w_soft_min);
          A_FL_SOFT_MAX: rd_data = sx28(w_soft_max);
          A_FL_TRACKING_LIMIT: rd_data = sx28(w_tracking_limit);
          A_FL_STALL_DUTY: rd_data = sx16(w_stall_duty);
          A_FL_STALL_DUTY_NEG: rd_data = sx16(w_stall_duty_neg);
          A_FL_STALL_TRAVEL: rd_data = sx28(w_stall_travel);
          A_FL_TRACKING_TICKS: rd_data = {16'd0, w_tracking_ticks};
          default: rd_data = 32'd0;
        endcase
      end
    endcase
  end

  // ---------------------------------------------------------------- the step
  wire [95:0] codes16;
  genvar g;
  generate
    for (g = 0; g < 6; g = g + 1) begin : widen
      assign codes16[16 * g +: 16] = {4'd0, codes[12 * g +: 12]};
    end
  endgenerate

  pl_fastloop step (
      .clk(clk), .rst_n(rst_n), .start(start), .run(start_run), .has_setpoint(start_setpoint),
      .clear(start_clear), .adc_code(codes16), .sp_target(s_target), .sp_rate(s_rate),
      .sp_duty_ff(s_ff), .cal_offset(s_offset), .cal_gain(s_gain), .position_alpha(s_pos_alpha),
      .velocity_alpha(s_vel_alpha), .kp(s_kp), .ki(s_ki), .hold_enter(s_hold_enter),
      .hold_leave(s_hold_leave), .soft_min(s_soft_min), .soft_max(s_soft_max),
      .tracking_limit(s_tracking_limit), .stall_duty(s_stall_duty),
      .stall_duty_neg(s_stall_duty_neg), .stall_travel(s_stall_travel),
      .tracking_ticks(s_tracking_ticks), .busy(busy), .done(done), .duty(duty),
      .position(position), .velocity(velocity), .reference_out(reference),
      .invalid_code(invalid_code), .open_pot(open_pot), .tracking(tracking),
      .stale_setpoint(stale_setpoint), .saturated(saturated), .soft_limited(soft_limited),
      .primed_out(primed), .holding_out(holding));
endmodule

`default_nettype wire
