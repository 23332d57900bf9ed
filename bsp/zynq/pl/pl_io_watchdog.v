// Part of the PL I/O block (pl_io.v, docs/pl_io.md).
`default_nettype none

// The watchdog starts expired (reset), so the drives stay off until the firmware has
// cleared it, and it stays expired (latched) until cleared again: a processor that stops
// kicking cannot turn the drives back on by kicking later, only by clearing, which the
// firmware does when it arms. Clearing also reloads the timer, so "clear, then enable
// plus kick" has the whole timeout between the two writes.
module pl_io_watchdog #(
    parameter integer CLK_PER_US = 50
) (
    input  wire        clk,
    input  wire        rst_n,
    input  wire [15:0] timeout_us,
    input  wire        kick,
    input  wire        clear,
    output reg         expired
);
  localparam integer LAST_I = CLK_PER_US - 1;
  localparam [15:0] LAST = LAST_I[15:0];
  reg [15:0] us_left;
  reg [15:0] prescale;
  wire       us_tick = prescale == LAST;

  always @(posedge clk) begin
    if (!rst_n) begin
      expired <= 1'b1;
      us_left <= 16'd0;
      prescale <= 16'd0;
    end else begin
      prescale <= us_tick ? 16'd0 : prescale + 16'd1;
      if (kick || clear) begin
        us_left <= timeout_us;
        prescale <= 16'd0;
        if (clear) expired <= 1'b0;
      end else if (!expired && us_tick) begin
        if (us_left <= 16'd1) begin
          us_left <= 16'd0;
          expired <= 1'b1;
        end else begin
          us_left <= us_left - 16'd1;
        end
      end
    end
  end
endmodule

`default_nettype wire
