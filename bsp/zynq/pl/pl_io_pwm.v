// Part of the PL I/O block (pl_io.v, docs/pl_io.md).
`default_nettype none

// Six PWM channels on one counter. A period is pwm_period clocks (0: outputs off); the
// duties and the period are taken at the start of each period, so a write never shortens
// or splits the pulse under way. A Q1.15 duty d is on for floor(|d| * period / 2^15)
// clocks from the period's start: -32768 is exactly 100 %, 32767 one part in 32768 less.
// Positive: IN1 high; negative: IN2 high; zero on-time, or the drives off: EN and both
// inputs low, so the L298N lets the motor coast (the self-locking screw holds the leg).
module pl_io_pwm (
    input  wire        clk,
    input  wire        rst_n,
    input  wire [15:0] period,
    input  wire        drives_on,
    input  wire [15:0] duty0,
    input  wire [15:0] duty1,
    input  wire [15:0] duty2,
    input  wire [15:0] duty3,
    input  wire [15:0] duty4,
    input  wire [15:0] duty5,
    output wire [5:0]  en,
    output wire [5:0]  in1,
    output wire [5:0]  in2
);
  reg  [15:0] count;
  reg  [15:0] period_now;
  reg  [15:0] on_clocks [0:5];
  reg  [5:0]  forward;
  reg  [5:0]  pulse;
  wire [15:0] duty [0:5];
  assign duty[0] = duty0;
  assign duty[1] = duty1;
  assign duty[2] = duty2;
  assign duty[3] = duty3;
  assign duty[4] = duty4;
  assign duty[5] = duty5;

  wire period_start = period_now == 16'd0 || count == period_now - 16'd1;

  // |d| as 16 bits (32768 for -32768), times the period, over 2^15.
  function [15:0] on_time;
    input [15:0] d;
    input [15:0] p;
    reg   [15:0] mag;
    /* verilator lint_off UNUSEDSIGNAL */
    reg   [31:0] product;  // the fraction, bits 14-0, is floored away
    /* verilator lint_on UNUSEDSIGNAL */
    begin
      mag = d[15] ? (~d + 16'd1) : d;
      product = mag * p;
      on_time = product[30:15];  // bit 31 stays 0: |d| <= 2^15
    end
  endfunction

  integer i;
  always @(posedge clk) begin
    if (!rst_n) begin
      count <= 16'd0;
      period_now <= 16'd0;
      forward <= 6'd0;
      pulse <= 6'd0;
      for (i = 0; i < 6; i = i + 1) on_clocks[i] <= 16'd0;
    end else if (period_start) begin
      count <= 16'd0;
      period_now <= period;
      for (i = 0; i < 6; i = i + 1) begin
        on_clocks[i] <= on_time(duty[i], period);
        forward[i] <= ~duty[i][15];
        pulse[i] <= on_time(duty[i], period) != 16'd0;
      end
    end else begin
      count <= count + 16'd1;
      for (i = 0; i < 6; i = i + 1) begin
        if (count + 16'd1 >= on_clocks[i]) pulse[i] <= 1'b0;
      end
    end
  end

  wire [5:0] active;
  genvar c;
  generate
    for (c = 0; c < 6; c = c + 1) begin : channel
      assign active[c] = drives_on && period_now != 16'd0 && on_clocks[c] != 16'd0;
      assign en[c] = active[c] && pulse[c];
      assign in1[c] = active[c] && forward[c];
      assign in2[c] = active[c] && !forward[c];
    end
  endgenerate
endmodule

`default_nettype wire
