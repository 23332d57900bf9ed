// Part of the PL I/O block (pl_io.v, docs/pl_io.md).
`default_nettype none

// The ADC128S022's scan: chip select low for six 16-clock frames, SPI mode 3 (SCLK idles
// high; the ADC shifts DOUT out on falling edges and latches DIN on rising edges). Each
// frame's DIN carries the address of the next conversion (bits 5-3 of its first byte),
// which the converter keeps while CS is high; after power-up it is IN0. The last frame asks
// for IN0 again, so every scan starts there: frame k returns IN k and sends k + 1. DOUT is 4 zeros then DB11-DB0, taken here two clocks after each rising edge
// (DOUT holds until the next falling edge, half an SCLK period later).
module pl_io_adc #(
    parameter integer SCLK_DIV = 16
) (
    input  wire        clk,
    input  wire        rst_n,
    input  wire        start,
    output reg         cs_n,
    output reg         sclk,
    output reg         din,
    input  wire        dout,
    output reg  [71:0] codes,
    output reg         done
);
  localparam integer LAST_I = SCLK_DIV - 1;    // the falling edge's clock within a bit
  localparam integer RISE_I = SCLK_DIV / 2 - 1;  // the rising edge's
  localparam integer TAKE_I = SCLK_DIV / 2 + 1;  // DOUT taken
  localparam [15:0] LAST = LAST_I[15:0];
  localparam [15:0] RISE = RISE_I[15:0];
  localparam [15:0] TAKE = TAKE_I[15:0];
  reg        busy;
  reg [15:0] phase;  // clocks into the current bit
  reg [3:0]  bit_n;  // 0..15 within the frame
  reg [2:0]  frame;  // 0..5
  reg [10:0] shift;  // the frame's bits so far (the last 11 are the code's top)
  reg        dout_q;
  reg        started;  // the first bit time after CS falls has no clock edge: CS setup

  wire [2:0] next_addr = frame == 3'd5 ? 3'd0 : frame + 3'd1;
  wire [7:0] control = {2'b00, next_addr, 3'b000};

  always @(posedge clk) begin
    if (!rst_n) begin
      busy <= 1'b0;
      cs_n <= 1'b1;
      sclk <= 1'b1;
      din <= 1'b0;
      phase <= 16'd0;
      bit_n <= 4'd0;
      frame <= 3'd0;
      shift <= 11'd0;
      dout_q <= 1'b0;
      codes <= 72'd0;
      done <= 1'b0;
    end else begin
      dout_q <= dout;
      if (!busy) begin
        if (start) begin
          busy <= 1'b1;
          done <= 1'b0;
          cs_n <= 1'b0;  // CS setup: a whole bit time before the first falling edge
          phase <= 16'd0;
          bit_n <= 4'd0;
          frame <= 3'd0;
        end
      end else begin
        phase <= phase == LAST ? 16'd0 : phase + 16'd1;
        if (phase == LAST) begin
          // Falling edge of bit_n: DIN for it (MSB first; zero after the first byte).
          sclk <= 1'b0;
          din <= bit_n < 4'd8 ? control[3'd7 - bit_n[2:0]] : 1'b0;
        end else if (phase == RISE && !sclk) begin
          sclk <= 1'b1;  // rising edge: the ADC latches DIN
        end else if (phase == TAKE && sclk && !cs_n && started) begin
          // Two clocks after the rising edge: DOUT's bit (dout_q is one clock late).
          shift <= {shift[9:0], dout_q};
          if (bit_n == 4'd15) begin
            codes[12 * frame +: 12] <= {shift[10:0], dout_q};
            if (frame == 3'd5) begin
              busy <= 1'b0;
              cs_n <= 1'b1;
              done <= 1'b1;
            end else begin
              frame <= frame + 3'd1;
            end
          end
          bit_n <= bit_n + 4'd1;
        end
      end
    end
  end

  always @(posedge clk) begin
    if (!rst_n || !busy) started <= 1'b0;
    else if (phase == LAST) started <= 1'b1;
  end
endmodule

`default_nettype wire
