// The PL I/O block: the programmable-logic side of the Zynq image's contract
// (docs/pl_io.md has the register map and every choice the map in docs/hardware.md leaves open).
//
// One module per function and file, as LinuxCNC's hostmot2 does it: the AXI3 slave and
// the registers here; pl_io_pwm.v (six PWM channels on one counter), pl_io_adc.v (the
// ADC128S022 scan), pl_io_watchdog.v, and pl_io_fastloop.v (the fast loop in the fabric,
// pl_fastloop.v, and its registers at 0x100-0x27F). Everything runs on one clock (FCLK0, CLK_HZ) and one
// synchronous active-low reset (the PS's FCLK_RESET0_N).
//
// Verilog-2001, for Verilator and Yosys.
`default_nettype none

module pl_io #(
    parameter integer CLK_HZ = 50000000,     // FCLK0
    parameter integer STROBE_HZ = 1000,      // the fast loop's tick
    parameter integer SCLK_DIV = 16,         // clocks per ADC SCLK period: 3.125 MHz at 50 MHz
    parameter integer SCAN_LEAD = 2000,      // the scan starts this many clocks before the strobe
    parameter integer ID_BITS = 12           // GP0's AXI3 ID width
) (
    input  wire               clk,
    input  wire               rst_n,
    // AXI3 slave (the PS's M_AXI_GP0). WID is not used: GP0 never interleaves writes.
    // Of the addresses only the block's 4 KiB are decoded; a write burst ends on WLAST.
    input  wire [ID_BITS-1:0] s_axi_awid,
    /* verilator lint_off UNUSEDSIGNAL */
    input  wire [31:0]        s_axi_awaddr,
    input  wire [3:0]         s_axi_awlen,
    /* verilator lint_on UNUSEDSIGNAL */
    input  wire [1:0]         s_axi_awburst,
    input  wire               s_axi_awvalid,
    output reg                s_axi_awready,
    input  wire [31:0]        s_axi_wdata,
    input  wire [3:0]         s_axi_wstrb,  // bytes 2-3 of 0x00-0x54 are read-only
    input  wire               s_axi_wlast,
    input  wire               s_axi_wvalid,
    output reg                s_axi_wready,
    output reg  [ID_BITS-1:0] s_axi_bid,
    output wire [1:0]         s_axi_bresp,
    output reg                s_axi_bvalid,
    input  wire               s_axi_bready,
    input  wire [ID_BITS-1:0] s_axi_arid,
    /* verilator lint_off UNUSEDSIGNAL */
    input  wire [31:0]        s_axi_araddr,
    /* verilator lint_on UNUSEDSIGNAL */
    input  wire [3:0]         s_axi_arlen,
    input  wire [1:0]         s_axi_arburst,
    input  wire               s_axi_arvalid,
    output reg                s_axi_arready,
    output reg  [ID_BITS-1:0] s_axi_rid,
    output reg  [31:0]        s_axi_rdata,
    output wire [1:0]         s_axi_rresp,
    output reg                s_axi_rlast,
    output reg                s_axi_rvalid,
    input  wire               s_axi_rready,
    // Three L298N: per channel the enable (the PWM) and the two direction inputs.
    output wire [5:0]         drive_en,
    output wire [5:0]         drive_in1,
    output wire [5:0]         drive_in2,
    // ADC128S022 (8 channels, 12 bits, SPI mode 3; pots on IN0-IN5).
    output wire               adc_cs_n,
    output wire               adc_sclk,
    output wire               adc_din,
    input  wire               adc_dout,
    // IRQ_F2P[0]: high from the end of a strobe's fast-loop step until acknowledged (level).
    output wire               irq_tick
);
  localparam [31:0] ID_VALUE = 32'h53500001;  // "SP", interface version 1
  localparam integer STROBE_DIV = CLK_HZ / STROBE_HZ;
  localparam integer CLK_PER_US = CLK_HZ / 1000000;

  // Register offsets (byte addresses within the block's 4 KiB).
  localparam [11:0] A_ID = 12'h000, A_CONTROL = 12'h004, A_STATUS = 12'h008,
                    A_STROBES = 12'h00C, A_ADC0 = 12'h010, A_DUTY0 = 12'h030,
                    A_PWM_PERIOD = 12'h050, A_WATCHDOG_US = 12'h054;

  // STATUS bits.
  localparam integer S_WD_EXPIRED = 0;  // latched; write 1 to clear
  localparam integer S_DRIVES_ON = 1;   // enable set and the watchdog not expired
  localparam integer S_ADC_VALID = 2;   // a whole scan has been latched since reset
  localparam integer S_TICK = 3;        // a strobe not yet acknowledged (= irq_tick); write 1 to clear
  localparam integer S_FASTLOOP = 8;    // feature: the fast loop in the fabric (pl_io_fastloop.v)

  // ---------------------------------------------------------------- registers
  reg         ctrl_enable;
  reg  [15:0] duty_q15 [0:5];
  reg  [15:0] pwm_period;
  reg  [15:0] watchdog_us;
  reg         tick_pending;
  reg  [31:0] strobe_count;
  reg  [11:0] adc_code [0:5];
  reg         adc_valid;

  wire        wd_expired;
  wire        fabric_drives;  // FL_CONTROL.FABRIC (pl_io_fastloop.v)
  wire        fl_done;        // the fabric's step of this strobe is complete
  wire        drives_on = ctrl_enable & ~wd_expired;

  // Register writes of the AXI side, one word per clock (wr_*), decoded below.
  reg         wr_en;
  reg  [11:0] wr_addr;
  reg  [31:0] wr_data;
  reg  [3:0]  wr_strb;
  wire        wr_control = wr_en && wr_addr == A_CONTROL && wr_strb[0];
  wire        wr_status = wr_en && wr_addr == A_STATUS && wr_strb[0];
  wire        kick = wr_control && wr_data[1];
  wire        clear_expired = wr_status && wr_data[S_WD_EXPIRED];
  wire        ack_tick = wr_status && wr_data[S_TICK];

  // The strobe: the last clock of each 1 ms.
  reg  [31:0] strobe_phase;
  wire        strobe = strobe_phase == STROBE_DIV - 1;
  wire        scan_start = strobe_phase == STROBE_DIV - 1 - SCAN_LEAD;

  always @(posedge clk) begin
    if (!rst_n) strobe_phase <= 32'd0;
    else strobe_phase <= strobe ? 32'd0 : strobe_phase + 32'd1;
  end

  wire [71:0] scan_codes;  // six 12-bit codes of the last finished scan, channel 0 lowest
  wire        scan_done;

  integer i;
  always @(posedge clk) begin
    if (!rst_n) begin
      ctrl_enable <= 1'b0;
      pwm_period <= 16'd0;
      watchdog_us <= 16'd3000;
      tick_pending <= 1'b0;
      strobe_count <= 32'd0;
      adc_valid <= 1'b0;
      for (i = 0; i < 6; i = i + 1) begin
        duty_q15[i] <= 16'd0;
        adc_code[i] <= 12'd0;
      end
    end else begin
      if (wr_control) ctrl_enable <= wr_data[0];
      if (wr_en && wr_addr == A_PWM_PERIOD) begin
        if (wr_strb[0]) pwm_period[7:0] <= wr_data[7:0];
        if (wr_strb[1]) pwm_period[15:8] <= wr_data[15:8];
      end
      if (wr_en && wr_addr == A_WATCHDOG_US) begin
        if (wr_strb[0]) watchdog_us[7:0] <= wr_data[7:0];
        if (wr_strb[1]) watchdog_us[15:8] <= wr_data[15:8];
      end
      for (i = 0; i < 6; i = i + 1) begin
        if (wr_en && wr_addr == A_DUTY0 + {i[9:0], 2'b00}) begin
          if (wr_strb[0]) duty_q15[i][7:0] <= wr_data[7:0];
          if (wr_strb[1]) duty_q15[i][15:8] <= wr_data[15:8];
        end
      end
      // The strobe latches the scan that finished before it.
      if (strobe) begin
        strobe_count <= strobe_count + 32'd1;

        if (scan_done) begin
          adc_valid <= 1'b1;
          for (i = 0; i < 6; i = i + 1) adc_code[i] <= scan_codes[12 * i +: 12];
        end
      end
      // The tick is raised when the fabric's step of this strobe is done (~2.5 us after
      // it), so that whatever the tick reads, codes or the step's results, is this strobe's.
      // An acknowledge in the same clock leaves the new tick pending.
      if (fl_done) begin
        tick_pending <= 1'b1;
      end else if (ack_tick) begin
        tick_pending <= 1'b0;
      end
    end
  end

  assign irq_tick = tick_pending;

  reg  [31:0] status_word;
  always @(*) begin
    status_word = 32'd0;
    status_word[S_WD_EXPIRED] = wd_expired;
    status_word[S_DRIVES_ON] = drives_on;
    status_word[S_ADC_VALID] = adc_valid;
    status_word[S_TICK] = tick_pending;
    status_word[S_FASTLOOP] = 1'b1;
  end

  // The fast loop's registers (0x100-0x27F) read through pl_io_fastloop.v; the read
  // channel below asks for one address at a time.
  wire [11:0] rd_addr;
  wire [31:0] fl_rd_data;
  function [31:0] read_word;
    input [11:0] a;
    begin
      case (a)
        A_ID: read_word = ID_VALUE;
        A_CONTROL: read_word = {31'd0, ctrl_enable};  // the kick bit reads 0
        A_STATUS: read_word = status_word;
        A_STROBES: read_word = strobe_count;
        A_ADC0 + 12'h00: read_word = {20'd0, adc_code[0]};
        A_ADC0 + 12'h04: read_word = {20'd0, adc_code[1]};
        A_ADC0 + 12'h08: read_word = {20'd0, adc_code[2]};
        A_ADC0 + 12'h0C: read_word = {20'd0, adc_code[3]};
        A_ADC0 + 12'h10: read_word = {20'd0, adc_code[4]};
        A_ADC0 + 12'h14: read_word = {20'd0, adc_code[5]};
        A_DUTY0 + 12'h00: read_word = {{16{duty_q15[0][15]}}, duty_q15[0]};
        A_DUTY0 + 12'h04: read_word = {{16{duty_q15[1][15]}}, duty_q15[1]};
        A_DUTY0 + 12'h08: read_word = {{16{duty_q15[2][15]}}, duty_q15[2]};
        A_DUTY0 + 12'h0C: read_word = {{16{duty_q15[3][15]}}, duty_q15[3]};
        A_DUTY0 + 12'h10: read_word = {{16{duty_q15[4][15]}}, duty_q15[4]};
        A_DUTY0 + 12'h14: read_word = {{16{duty_q15[5][15]}}, duty_q15[5]};
        A_PWM_PERIOD: read_word = {16'd0, pwm_period};
        A_WATCHDOG_US: read_word = {16'd0, watchdog_us};
        default: read_word = fl_rd_data;  // 0x100-0x27F; unmapped: reads 0, writes ignored
      endcase
    end
  endfunction

  // ---------------------------------------------------------------- AXI3 write channel
  // One transaction at a time: the address, then its beats (an INCR burst walks the
  // words; FIXED and WRAP use the first word), then the response with AWID echoed.
  localparam [1:0] W_IDLE = 2'd0, W_DATA = 2'd1, W_RESP = 2'd2;
  reg [1:0]  w_state;
  reg [11:0] w_addr;
  reg [1:0]  w_burst;

  assign s_axi_bresp = 2'b00;
  assign s_axi_rresp = 2'b00;

  always @(posedge clk) begin
    if (!rst_n) begin
      w_state <= W_IDLE;
      s_axi_awready <= 1'b0;
      s_axi_wready <= 1'b0;
      s_axi_bvalid <= 1'b0;
      s_axi_bid <= {ID_BITS{1'b0}};
      w_addr <= 12'd0;
      w_burst <= 2'b01;
      wr_en <= 1'b0;
      wr_addr <= 12'd0;
      wr_data <= 32'd0;
      wr_strb <= 4'd0;
    end else begin
      wr_en <= 1'b0;
      case (w_state)
        W_IDLE: begin
          s_axi_awready <= 1'b1;
          if (s_axi_awvalid && s_axi_awready) begin
            s_axi_awready <= 1'b0;
            s_axi_bid <= s_axi_awid;
            w_addr <= {s_axi_awaddr[11:2], 2'b00};
            w_burst <= s_axi_awburst;
            s_axi_wready <= 1'b1;
            w_state <= W_DATA;
          end
        end
        W_DATA: begin
          if (s_axi_wvalid) begin
            wr_en <= 1'b1;
            wr_addr <= w_addr;
            wr_data <= s_axi_wdata;
            wr_strb <= s_axi_wstrb;
            if (w_burst == 2'b01) w_addr <= w_addr + 12'd4;
            if (s_axi_wlast) begin
              s_axi_wready <= 1'b0;
              s_axi_bvalid <= 1'b1;
              w_state <= W_RESP;
            end
          end
        end
        default: begin  // W_RESP
          if (s_axi_bready) begin
            s_axi_bvalid <= 1'b0;
            w_state <= W_IDLE;
          end
        end
      endcase
    end
  end

  // ---------------------------------------------------------------- AXI3 read channel
  reg [11:0] r_addr;
  reg [3:0]  r_left;
  reg [1:0]  r_burst;
  reg        r_busy;

  always @(posedge clk) begin
    if (!rst_n) begin
      s_axi_arready <= 1'b0;
      s_axi_rvalid <= 1'b0;
      s_axi_rlast <= 1'b0;
      s_axi_rdata <= 32'd0;
      s_axi_rid <= {ID_BITS{1'b0}};
      r_addr <= 12'd0;
      r_left <= 4'd0;
      r_burst <= 2'b01;
      r_busy <= 1'b0;
    end else if (!r_busy) begin
      s_axi_arready <= 1'b1;
      if (s_axi_arvalid && s_axi_arready) begin
        s_axi_arready <= 1'b0;
        s_axi_rid <= s_axi_arid;
        s_axi_rdata <= read_word(rd_addr);
        s_axi_rlast <= s_axi_arlen == 4'd0;
        s_axi_rvalid <= 1'b1;
        r_addr <= {s_axi_araddr[11:2], 2'b00} + ((s_axi_arburst == 2'b01) ? 12'd4 : 12'd0);
        r_left <= s_axi_arlen;
        r_burst <= s_axi_arburst;
        r_busy <= 1'b1;
      end
    end else if (s_axi_rready) begin
      if (r_left == 4'd0) begin
        s_axi_rvalid <= 1'b0;
        s_axi_rlast <= 1'b0;
        r_busy <= 1'b0;
      end else begin
        s_axi_rdata <= read_word(rd_addr);
        s_axi_rlast <= r_left == 4'd1;
        r_left <= r_left - 4'd1;
        if (r_burst == 2'b01) r_addr <= r_addr + 12'd4;
      end
    end
  end

  // The word the read channel takes this clock: the address phase's, or the burst's next.
  assign rd_addr = r_busy ? r_addr : {s_axi_araddr[11:2], 2'b00};

  // ---------------------------------------------------------------- functions
  pl_io_watchdog #(.CLK_PER_US(CLK_PER_US)) watchdog (
      .clk(clk), .rst_n(rst_n), .timeout_us(watchdog_us), .kick(kick),
      .clear(clear_expired), .expired(wd_expired));

  // The PWM's duties: the fabric fast loop's when FL_CONTROL.FABRIC, else DUTY0-5.
  wire [95:0] fl_duty;
  wire [15:0] pwm_duty [0:5];
  genvar g;
  generate
    for (g = 0; g < 6; g = g + 1) begin : duty_source
      assign pwm_duty[g] = fabric_drives ? fl_duty[16 * g +: 16] : duty_q15[g];
    end
  endgenerate

  pl_io_fastloop fastloop (
      .clk(clk), .rst_n(rst_n), .wr_en(wr_en), .wr_addr(wr_addr), .wr_data(wr_data),
      .wr_strb(wr_strb), .rd_addr(rd_addr), .rd_data(fl_rd_data), .strobe(strobe),
      .codes({adc_code[5], adc_code[4], adc_code[3], adc_code[2], adc_code[1], adc_code[0]}),
      .fabric_drives(fabric_drives), .duty(fl_duty), .done(fl_done));

  pl_io_pwm pwm (
      .clk(clk), .rst_n(rst_n), .period(pwm_period), .drives_on(drives_on),
      .duty0(pwm_duty[0]), .duty1(pwm_duty[1]), .duty2(pwm_duty[2]),
      .duty3(pwm_duty[3]), .duty4(pwm_duty[4]), .duty5(pwm_duty[5]),
      .en(drive_en), .in1(drive_in1), .in2(drive_in2));

  pl_io_adc #(.SCLK_DIV(SCLK_DIV)) adc (
      .clk(clk), .rst_n(rst_n), .start(scan_start), .cs_n(adc_cs_n), .sclk(adc_sclk),
      .din(adc_din), .dout(adc_dout), .codes(scan_codes), .done(scan_done));
endmodule

`default_nettype wire
