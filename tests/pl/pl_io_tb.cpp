// The PL I/O block (bsp/zynq/pl) under Verilator, clock by clock: its AXI3 slave as the
// PS's GP0 drives it, its PWM outputs as the L298N sees them, and an ADC128S022 model on
// its SPI pins. Every property of docs/pl_io.md is checked; prints "N passed, N failed"
// and exits non-zero on any failure.
#include <cstdint>
#include <cstdio>
#include <vector>

#include "Vpl_io.h"
#include "fastloop/fast_loop.hpp"
#include "pl_fast_loop.hpp"
#include "verilated.h"

namespace {

constexpr std::uint32_t kClockHz = 50000000;
constexpr std::uint32_t kStrobeClocks = kClockHz / 1000;
constexpr std::uint32_t kPeriod = 2500;  // 20 kHz at 50 MHz

// The ADC128S022 as its data sheet has it: CS falling starts a frame; DOUT shifts out 0000
// and DB11-DB0 on SCLK's falling edges; DIN is latched on its rising edges, bits 5-3 of the
// first byte the next conversion's channel, kept while CS is high (IN0 after power-up). The model also checks the
// pins: SCLK within 0.8-3.2 MHz inside a frame, DIN stable at each rising edge.
struct AdcModel {
  std::uint16_t value[8] = {};
  bool prev_cs_n = true, prev_sclk = true, prev_din = false;
  int bit = 0;  // falling edges in the current frame
  int rises = 0;
  int channel = 0;  // converted in this frame
  int pending = 0;  // the control register's address: the next conversion's channel
  std::uint8_t control = 0;
  std::uint16_t word = 0;
  std::uint64_t last_fall = 0, last_din_change = 0;
  std::uint64_t min_fall_gap = ~0ULL, max_fall_gap = 0;
  int din_violations = 0, frames = 0;
  std::vector<int> addresses;        // every frame's DIN address
  std::uint64_t sampled_at[8] = {};  // clock each channel was last converted at
  bool dout = false;

  void start_frame(std::uint64_t now) {
    word = value[channel] & 0x0FFF;
    sampled_at[channel] = now;
    bit = 0;
    rises = 0;
    control = 0;
    ++frames;
  }
  void on_clock(const Vpl_io& m, std::uint64_t now) {
    const bool cs_n = m.adc_cs_n, sclk = m.adc_sclk, din = m.adc_din;
    if (din != prev_din) last_din_change = now;
    if (prev_cs_n && !cs_n) {
      channel = pending;
      start_frame(now);
      dout = false;
    }
    if (!cs_n && prev_sclk && !sclk) {  // falling edge
      if (bit > 0) {
        const std::uint64_t gap = now - last_fall;
        if (gap < min_fall_gap) min_fall_gap = gap;
        if (gap > max_fall_gap) max_fall_gap = gap;
      }
      last_fall = now;
      ++bit;
      dout = (word >> (16 - bit)) & 1U;
    }
    if (!cs_n && !prev_sclk && sclk) {                  // rising edge
      if (now - last_din_change < 2) ++din_violations;  // DIN changed at the edge itself
      if (rises < 8) control = static_cast<std::uint8_t>((control << 1) | (din ? 1 : 0));
      ++rises;
      if (rises == 16) {
        pending = (control >> 3) & 7;
        addresses.push_back(pending);
        channel = pending;
        start_frame(now);  // the next frame (if CS stays low) converts it
      }
    }
    if (cs_n) dout = false;
    prev_cs_n = cs_n;
    prev_sclk = sclk;
    prev_din = din;
  }
};

struct Bench {
  Vpl_io m;
  AdcModel adc;
  std::uint64_t now = 0;
  int passed = 0, failed = 0;

  Bench() {
    m.rst_n = 0;
    for (int k = 0; k < 4; ++k) tick();
    m.rst_n = 1;
    tick();
  }
  void tick() {
    m.adc_dout = adc.dout;
    m.clk = 0;
    m.eval();
    m.clk = 1;
    m.eval();
    ++now;
    adc.on_clock(m, now);
  }
  void run(std::uint64_t clocks) {
    for (std::uint64_t k = 0; k < clocks; ++k) tick();
  }
  void check(bool ok, const char* what) {
    if (ok) {
      ++passed;
    } else {
      ++failed;
      std::printf("FAIL: %s (clock %llu)\n", what, static_cast<unsigned long long>(now));
    }
  }

  // One AXI3 write of one beat; returns BID.
  unsigned write(std::uint32_t addr, std::uint32_t data, unsigned strb = 0xF, unsigned id = 0x2A5) {
    m.s_axi_awid = id;
    m.s_axi_awaddr = 0x43C00000U + addr;
    m.s_axi_awlen = 0;
    m.s_axi_awburst = 1;
    m.s_axi_awvalid = 1;
    int guard = 0;
    while (!m.s_axi_awready && guard++ < 100) tick();
    tick();  // address taken
    m.s_axi_awvalid = 0;
    m.s_axi_wdata = data;
    m.s_axi_wstrb = strb;
    m.s_axi_wlast = 1;
    m.s_axi_wvalid = 1;
    guard = 0;
    while (!m.s_axi_wready && guard++ < 100) tick();
    tick();
    m.s_axi_wvalid = 0;
    m.s_axi_bready = 1;
    guard = 0;
    while (!m.s_axi_bvalid && guard++ < 100) tick();
    const unsigned bid = m.s_axi_bid;
    check(m.s_axi_bresp == 0, "BRESP OKAY");
    tick();
    m.s_axi_bready = 0;
    return bid;
  }
  // An AXI3 read of len + 1 beats (INCR); returns the data, and the RID / RLAST seen.
  std::vector<std::uint32_t> read_burst(std::uint32_t addr, unsigned len, unsigned id, unsigned* rid = nullptr,
                                        bool* last_ok = nullptr) {
    m.s_axi_arid = id;
    m.s_axi_araddr = 0x43C00000U + addr;
    m.s_axi_arlen = len;
    m.s_axi_arburst = 1;
    m.s_axi_arvalid = 1;
    int guard = 0;
    while (!m.s_axi_arready && guard++ < 100) tick();
    tick();
    m.s_axi_arvalid = 0;
    m.s_axi_rready = 1;
    std::vector<std::uint32_t> out;
    bool last_right = true;
    guard = 0;
    while (out.size() < len + 1 && guard++ < 100) {
      if (m.s_axi_rvalid) {
        out.push_back(m.s_axi_rdata);
        if (rid) *rid = m.s_axi_rid;
        const bool should_be_last = out.size() == len + 1;
        if (static_cast<bool>(m.s_axi_rlast) != should_be_last) last_right = false;
        check(m.s_axi_rresp == 0, "RRESP OKAY");
      }
      tick();
    }
    m.s_axi_rready = 0;
    if (last_ok) *last_ok = last_right;
    return out;
  }
  std::uint32_t read(std::uint32_t addr) { return read_burst(addr, 0, 1)[0]; }

  // Clocks each channel's EN is high, and whether IN1 / IN2 were ever high, over `clocks`.
  struct Drive {
    std::uint32_t en_clocks[6] = {};
    bool in1[6] = {}, in2[6] = {}, both = false, en_without_direction = false;
  };
  Drive watch(std::uint32_t clocks) {
    Drive d;
    for (std::uint32_t k = 0; k < clocks; ++k) {
      tick();
      for (int c = 0; c < 6; ++c) {
        const bool en = (m.drive_en >> c) & 1U, a = (m.drive_in1 >> c) & 1U, b = (m.drive_in2 >> c) & 1U;
        if (en) ++d.en_clocks[c];
        if (a) d.in1[c] = true;
        if (b) d.in2[c] = true;
        if (a && b) d.both = true;  // would brake (or short a bridge leg's pair): never
        if (en && !a && !b) d.en_without_direction = true;
      }
    }
    return d;
  }
  bool outputs_all_low() const { return m.drive_en == 0 && m.drive_in1 == 0 && m.drive_in2 == 0; }
};

constexpr std::uint32_t kId = 0x00, kControl = 0x04, kStatus = 0x08, kStrobes = 0x0C, kAdc0 = 0x10, kDuty0 = 0x30,
                        kPeriodReg = 0x50, kWatchdogUs = 0x54;
constexpr std::uint32_t kEnable = 1U << 0, kKick = 1U << 1;
constexpr std::uint32_t kWdExpired = 1U << 0, kDrivesOn = 1U << 1, kAdcValid = 1U << 2, kTick = 1U << 3;

constexpr std::uint32_t kFlControl = 0x100, kFlSteps = 0x104, kFlLatency = 0x108, kFlFlags0 = 0x10C, kFlFlags1 = 0x110,
                        kFlTarget0 = 0x120, kFlRate0 = 0x140, kFlDutyFf0 = 0x160, kFlCalGain0 = 0x1A0, kFlKp = 0x1C8,
                        kFlOutDuty0 = 0x200, kFlOutPosition0 = 0x220, kFlOutReference0 = 0x260;
constexpr std::uint32_t kFabric = 1U << 0, kRun = 1U << 1, kClear = 1U << 2, kPost = 1U << 3;
constexpr std::uint32_t kFastloopFeature = 1U << 8;

void registers(Bench& b) {
  unsigned rid = 0;
  bool last = false;
  const auto id = b.read_burst(kId, 0, 0x155, &rid, &last);
  b.check(id[0] == 0x53500001U, "ID reads 0x53500001");
  b.check(rid == 0x155 && last, "RID echoes ARID, RLAST on the single beat");
  b.check(b.write(kDuty0, 0xFFFF8000U, 0xF, 0x3C1) == 0x3C1, "BID echoes AWID");
  b.check(b.read(kDuty0) == 0xFFFF8000U, "a duty reads back sign-extended (-32768)");
  b.write(kDuty0 + 4, 0x1234);
  b.check(b.read(kDuty0 + 4) == 0x1234U, "a positive duty reads back");
  b.write(kDuty0 + 4, 0x0000AB00U, 0x2);
  b.check(b.read(kDuty0 + 4) == 0xFFFFAB34U, "byte strobes: only the written byte changes");
  b.write(kId, 0);
  b.check(b.read(kId) == 0x53500001U, "ID ignores writes");
  b.check(b.read(0x0FC) == 0, "an unmapped word reads 0 (OKAY)");
  b.check(b.read(kWatchdogUs) == 3000, "the watchdog timeout resets to 3000 us");
  const std::uint32_t st = b.read(kStatus);
  b.check((st & kWdExpired) != 0 && (st & kDrivesOn) == 0, "out of reset the watchdog is expired, drives off");
  for (int c = 0; c < 6; ++c) b.write(kDuty0 + 4U * c, 0);
}

void pwm_and_watchdog(Bench& b) {
  b.write(kPeriodReg, kPeriod);
  b.write(kWatchdogUs, 3000);
  const std::int16_t duty[6] = {16384, -32768, 0, 1, 32767, -16384};
  const std::uint32_t on[6] = {1250, 2500, 0, 0, 2499, 1250};  // floor(|d| * 2500 / 2^15)
  for (int c = 0; c < 6; ++c) b.write(kDuty0 + 4U * c, static_cast<std::uint16_t>(duty[c]));

  // Enable and kick while expired: nothing drives.
  b.write(kControl, kEnable | kKick);
  Bench::Drive d = b.watch(3 * kPeriod);
  bool any = false;
  for (int c = 0; c < 6; ++c) any = any || d.en_clocks[c] || d.in1[c] || d.in2[c];
  b.check(!any, "expired: enable plus kick drives nothing until the watchdog is cleared");
  b.check((b.read(kStatus) & kWdExpired) != 0, "kicking does not clear the latch");

  // Cleared, then enable plus kick in one write: every channel at its duty.
  b.write(kStatus, kWdExpired);
  b.write(kControl, kEnable | kKick);
  b.check((b.read(kStatus) & (kDrivesOn | kWdExpired)) == kDrivesOn, "cleared: enable plus kick turns the drives on");
  b.run(2 * kPeriod);  // the new duties are in from the next period on
  d = b.watch(4 * kPeriod);
  for (int c = 0; c < 6; ++c) {
    char what[96];
    std::snprintf(what, sizeof what, "channel %d: on %u clocks a period (duty %d)", c, 4 * on[c], duty[c]);
    b.check(d.en_clocks[c] == 4 * on[c], what);
    std::snprintf(what, sizeof what, "channel %d: direction lines", c);
    const bool expect1 = on[c] > 0 && duty[c] > 0, expect2 = on[c] > 0 && duty[c] < 0;
    b.check(d.in1[c] == expect1 && d.in2[c] == expect2, what);
  }
  b.check(!d.both && !d.en_without_direction, "never both inputs high, never EN without a direction");

  // A duty written in the middle of a period: every pulse is the old one or the new one,
  // never cut short, and from the next period on the new one.
  b.run(700);             // somewhere inside the on-time of channel 0
  b.write(kDuty0, 8192);  // 625 clocks
  std::vector<std::uint32_t> widths;
  std::uint32_t run = 0;
  bool prev = (b.m.drive_en & 1U) != 0;
  bool in_first = prev;  // a pulse already under way when the watch began
  for (std::uint32_t k = 0; k < 4 * kPeriod; ++k) {
    b.tick();
    const bool en = (b.m.drive_en & 1U) != 0;
    if (en) ++run;
    if (prev && !en) {
      if (!in_first) widths.push_back(run);
      in_first = false;
      run = 0;
    }
    if (!prev && en) run = 1;
    prev = en;
  }
  bool only_old_or_new = !widths.empty();
  for (std::uint32_t w : widths) only_old_or_new = only_old_or_new && (w == 1250 || w == 625);
  b.check(only_old_or_new && widths.back() == 625, "a new duty is taken at the start of a period, whole");

  // The watchdog: 100 us without a kick drops every output, latched.
  b.write(kWatchdogUs, 100);
  b.write(kControl, kEnable | kKick);
  const std::uint64_t kicked = b.now;
  std::uint64_t off_at = 0;
  for (int k = 0; k < 20000 && !off_at; ++k) {
    b.tick();
    if ((b.read(kStatus) & kWdExpired) != 0) off_at = b.now;
  }
  // The status is polled (each read ~4 clocks), so the expiry is seen within a few clocks.
  const long long late = static_cast<long long>(off_at - kicked) - 100 * 50;
  b.check(off_at != 0 && late >= -5 && late <= 20, "the watchdog expires 100 us after the last kick");
  b.check(b.outputs_all_low(), "expired: EN, IN1 and IN2 all low (the motors coast)");
  b.write(kControl, kEnable | kKick);
  b.run(kPeriod);
  b.check(b.outputs_all_low() && (b.read(kStatus) & kWdExpired), "a late kick does not bring the drives back");

  // Kicked every 50 us the drives stay on for 2 ms.
  b.write(kStatus, kWdExpired);
  b.write(kControl, kEnable | kKick);
  bool stayed = true;
  for (int k = 0; k < 40; ++k) {
    b.run(50 * 50 - 30);
    b.write(kControl, kEnable | kKick);
    stayed = stayed && (b.read(kStatus) & kDrivesOn);
  }
  b.check(stayed, "kicked in time the drives stay on");

  // Enable off: everything low at once, without waiting for the period's end.
  b.write(kControl, 0);
  b.check(b.outputs_all_low(), "disabled: every output low at once");
  b.write(kWatchdogUs, 3000);
}

void adc_and_strobe(Bench& b) {
  const std::uint16_t v1[8] = {100, 1000, 2047, 3000, 4095, 0, 1234, 4321};
  for (int c = 0; c < 8; ++c) b.adc.value[c] = v1[c];
  b.write(kStatus, kTick);
  // Two strobes: the scan before each is latched at it.
  std::vector<std::uint64_t> rises;
  bool prev = b.m.irq_tick;
  for (std::uint32_t k = 0; k < 3 * kStrobeClocks; ++k) {
    b.tick();
    if (!prev && b.m.irq_tick) {
      rises.push_back(b.now);
      b.write(kStatus, kTick);  // acknowledge, as the tick handler does
      b.check(!b.m.irq_tick, "acknowledged: IRQ low");
    }
    prev = b.m.irq_tick;
  }
  b.check(rises.size() >= 2 && rises[1] - rises[0] == kStrobeClocks, "the strobe is exactly 1 kHz");
  const std::uint32_t st = b.read(kStatus);
  b.check((st & kAdcValid) != 0, "after a strobe the codes are valid");
  unsigned rid = 0;
  bool last = false;
  const auto codes = b.read_burst(kAdc0, 5, 9, &rid, &last);
  bool same = codes.size() == 6;
  for (int c = 0; c < 6 && same; ++c) same = codes[c] == v1[c];
  b.check(same, "the six codes are the pots' (an INCR burst of six)");
  b.check(last && rid == 9, "the burst's RLAST and RID");
  bool addresses_right = b.adc.addresses.size() >= 12;
  for (std::size_t k = 0; k < b.adc.addresses.size() && addresses_right; ++k) {
    addresses_right = b.adc.addresses[k] == static_cast<int>((k + 1) % 6);
  }
  b.check(addresses_right, "each frame asks for the next channel: 1, 2, 3, 4, 5, 0");
  b.check(b.adc.min_fall_gap >= 16 && b.adc.max_fall_gap <= 62, "SCLK within 0.8-3.2 MHz (16 clocks: 3.125 MHz)");
  b.check(b.adc.din_violations == 0, "DIN is stable at every rising edge");

  // Sample age: the scan starts 2000 clocks (40 us) before the strobe.
  const std::uint32_t n0 = b.read(kStrobes);
  const std::uint16_t v2[8] = {4000, 3000, 2000, 1000, 10, 4095, 0, 0};
  for (int c = 0; c < 8; ++c) b.adc.value[c] = v2[c];
  prev = b.m.irq_tick;
  std::uint64_t strobe_at = 0;
  for (std::uint32_t k = 0; k < 2 * kStrobeClocks && !strobe_at; ++k) {
    b.tick();
    if (!prev && b.m.irq_tick) strobe_at = b.now;
    prev = b.m.irq_tick;
  }
  // The IRQ rises as the fabric's step ends, FL_LATENCY clocks after the strobe.
  const std::uint32_t step_clocks = b.read(kFlLatency);
  b.check(step_clocks > 0 && step_clocks <= 200, "the IRQ follows the strobe by the step's latency");
  strobe_at -= step_clocks;
  std::uint64_t worst_age = 0, best_age = ~0ULL;
  for (int c = 0; c < 6; ++c) {
    const std::uint64_t age = strobe_at - b.adc.sampled_at[c];
    if (age > worst_age) worst_age = age;
    if (age < best_age) best_age = age;
  }
  std::printf("sample age at the strobe: %.1f-%.1f us (channel 5 to channel 0)\n", best_age / 50.0, worst_age / 50.0);
  b.check(worst_age <= 2000 && best_age > 0, "every code latched at a strobe is at most 40 us old");
  same = true;
  for (int c = 0; c < 6; ++c) same = same && b.read(kAdc0 + 4U * c) == v2[c];
  b.check(same, "new pot values appear at the next strobe");
  b.check(b.read(kStrobes) >= n0 + 1, "the strobe counter counts");
  b.write(kStatus, kTick);
}

// The fast loop in the fabric through its registers (docs/pl_io.md, "The fast loop in the
// fabric"); its arithmetic is pl_fastloop_tb's, bit for bit against the C++. Here: the
// feature bit, the tuning's reset values, whole-word writes, the step on every strobe and
// its latency, a posted setpoint driving the PWM pins while DUTY0-5 say otherwise, the
// tick IRQ at the step's end, and an open pot latched and cleared.

// Runs to just after the next strobe's IRQ rise (acknowledging it); returns its clock.
std::uint64_t next_tick(Bench& b) {
  bool prev = b.m.irq_tick;
  for (std::uint32_t k = 0; k < 2 * kStrobeClocks; ++k) {
    b.tick();
    if (!prev && b.m.irq_tick) {
      const std::uint64_t at = b.now;
      b.write(kStatus, kTick);
      return at;
    }
    prev = b.m.irq_tick;
  }
  return 0;
}

void fabric_fast_loop(Bench& b) {
  b.check((b.read(kStatus) & kFastloopFeature) != 0, "STATUS bit 8: this build has the fast loop in the fabric");
  b.check(b.read(kFlControl) == 0, "FL_CONTROL resets to 0: the CPU's duties drive the PWM");
  const std::uint32_t kp = b.read(kFlKp);
  const std::uint32_t gain = b.read(kFlCalGain0);
  b.check(kp == 8000 && gain == 116553, "the tuning resets to kFastConfig's (kp 250/m, gain 0.2 m / 3685 codes)");
  b.write(kFlKp, 0x12345678U, 0x1);
  b.check(b.read(kFlKp) == kp, "a write with a byte lane off is ignored (the fast loop's words are whole)");

  // The pots stand at code 2000 from the first scan on (main), so the first step primes
  // every channel at its stroke and the filter holds it there exactly.
  std::uint64_t cpu_rise = 0;
  for (int k = 0; k < 4; ++k) cpu_rise = next_tick(b);
  // At the IRQ's rise this strobe's step is already counted: the tick reads its results.
  b.check(b.read(kFlSteps) == b.read(kStrobes), "when the tick IRQ rises, the strobe's step is done");
  const std::uint32_t steps0 = b.read(kFlSteps);
  next_tick(b);
  b.check(b.read(kFlSteps) == steps0 + 1, "one step per strobe");
  const std::uint32_t flags1 = b.read(kFlFlags1);
  b.check(((flags1 >> 16) & 0x3FU) == 0x3FU, "every channel primed from its code");
  // convert<Position>((2000 - 205) * 116553 * 2^-31): round to nearest off 4 bits.
  const std::int64_t stroke = ((2000 - 205) * 116553LL + 8) >> 4;
  b.check(b.read(kFlOutPosition0) == static_cast<std::uint32_t>(stroke),
          "position = the calibrated stroke of the code");
  b.check(b.read(kFlOutReference0) == static_cast<std::uint32_t>(stroke), "not running: the reference follows the leg");
  const std::uint32_t latency = b.read(kFlLatency);
  std::printf("fabric fast loop, not running: strobe to the step's end in %u clocks (%.2f us)\n", latency,
              latency / 50.0);
  b.check(latency > 0 && latency <= 200, "the step is done within 200 clocks (4 us) of the strobe");

  // Hand the drives over: a setpoint 5 mm out on every leg, posted; DUTY0-5 say full
  // reverse, and must not be what the pins do.
  const std::uint32_t target = static_cast<std::uint32_t>(stroke + 671089);  // + 5 mm
  for (int c = 0; c < 6; ++c) {
    b.write(kFlTarget0 + 4U * c, target);
    b.write(kFlRate0 + 4U * c, 0);
    b.write(kFlDutyFf0 + 4U * c, 0);
    b.write(kDuty0 + 4U * c, 0x8000);
  }
  b.write(kFlControl, kFabric | kRun | kPost);
  b.check((b.read(kFlControl) & kPost) != 0, "POST reads 1 until the strobe takes the setpoint");
  b.write(kPeriodReg, kPeriod);
  b.write(kStatus, kWdExpired);
  b.write(kControl, kEnable | kKick);
  std::uint64_t fabric_rise = 0;
  for (int k = 0; k < 6; ++k) {
    fabric_rise = next_tick(b);
    b.write(kControl, kEnable | kKick);
  }
  b.check((b.read(kFlControl) & kPost) == 0, "the strobe took the setpoint");
  const long long shift = static_cast<long long>((fabric_rise - cpu_rise) % kStrobeClocks);
  const std::uint32_t run_latency = b.read(kFlLatency);
  std::printf("fabric fast loop, running: strobe to the last duty and the IRQ in %u clocks (%.2f us)\n", run_latency,
              run_latency / 50.0);
  b.check(shift == static_cast<long long>(run_latency) - static_cast<long long>(latency) && run_latency <= 200,
          "the tick IRQ rises as the step ends (a longer step when running), within 200 clocks of the strobe");
  const std::int32_t duty0 = static_cast<std::int32_t>(b.read(kFlOutDuty0));
  b.check(duty0 > 0 && duty0 <= 31130, "the fabric drives channel 0 out, towards its target");
  Bench::Drive d = b.watch(4 * kPeriod);
  bool all_out = true;
  for (int c = 0; c < 6; ++c) all_out = all_out && d.in1[c] && !d.in2[c] && d.en_clocks[c] > 0;
  b.check(all_out, "the pins carry the fabric's duties (IN1, outwards), not DUTY0-5's full reverse");
  b.check(!d.both && !d.en_without_direction, "fabric mode: never both inputs high, never EN without a direction");

  // An open pot: latched after three invalid codes, every duty off; cleared by CLEAR.
  b.adc.value[2] = 0;
  for (int k = 0; k < 5; ++k) {
    next_tick(b);
    b.write(kControl, kEnable | kKick);
  }
  const std::uint32_t flags0 = b.read(kFlFlags0);
  b.check(((flags0 >> 8) & 0x3FU) == 0x04U, "channel 2's open pot is latched in FL_FLAGS0");
  bool off = true;
  for (int c = 0; c < 6; ++c) off = off && b.read(kFlOutDuty0 + 4U * c) == 0;
  b.run(2 * kPeriod);
  b.check(off && b.m.drive_en == 0, "a fault: every fabric duty 0, no EN");
  b.adc.value[2] = 2000;
  next_tick(b);
  b.check(((b.read(kFlFlags0) >> 8) & 0x3FU) == 0x04U, "a good code again does not clear the latch");
  b.write(kFlControl, kFabric | kRun | kClear | kPost);
  next_tick(b);
  b.check((b.read(kFlFlags0) & 0x01FFFF00U) == 0, "CLEAR: the latched faults are gone at the next strobe");
  b.check((b.read(kFlControl) & kClear) == 0, "CLEAR reads 0 once done");

  b.write(kFlControl, 0);
  b.write(kControl, 0);
  b.check(b.outputs_all_low(), "handed back and disabled: every output low");
  b.run(4 * kStrobeClocks);  // unkicked, the watchdog expires again for the next section
  b.write(kStatus, kTick);
}

// The image's own fabric stepper (bsp/zynq/pl_fast_loop.hpp, the code the Zynq runs) over
// AXI against the block, on a fresh block: every tick's outputs it reads must be those of
// fast_step_built_in stepped on the codes the strobe latched, with what the stepper posted
// one tick before (setpoints, run, clear, tuning). This proves the register protocol both
// ways and the one-strobe delay docs/pl_io.md states.
struct AxiRegs {
  explicit AxiRegs(void* ctx) : bench(static_cast<Bench*>(ctx)) {}
  std::uint32_t read(std::uintptr_t offset) const { return bench->read(static_cast<std::uint32_t>(offset)); }
  void write(std::uintptr_t offset, std::uint32_t value) const {
    bench->write(static_cast<std::uint32_t>(offset), value);
  }
  Bench* bench;
};
using Stepper = stewart::bsp::zynq::PlFastLoopT<AxiRegs>;

bool same_outputs(const stewart::fastloop::FastOutputs& a, const stewart::fastloop::FastOutputs& b) {
  bool same = a.invalid_code == b.invalid_code && a.open_pot == b.open_pot && a.tracking == b.tracking &&
              a.stale_setpoint == b.stale_setpoint && a.saturated == b.saturated && a.soft_limited == b.soft_limited &&
              a.primed == b.primed && a.holding == b.holding;
  for (int i = 0; i < 6; ++i) {
    same = same && a.duty[i] == b.duty[i] && a.position[i] == b.position[i] && a.velocity[i] == b.velocity[i] &&
           a.reference[i] == b.reference[i];
  }
  return same;
}

void firmware_stepper(Bench& b) {
  using namespace stewart::fastloop;
  Stepper::forget_tuning();
  b.check(Stepper::present(&b), "the image's stepper sees the fast-loop feature bit");
  double leg_m[6];
  for (int i = 0; i < 6; ++i) {
    leg_m[i] = 0.05 + 0.02 * i;
    b.adc.value[i] = static_cast<std::uint16_t>(205 + leg_m[i] / 0.2 * 3685 + 0.5);
  }
  FastState reference = initial_fast_state();  // the C++ step, one strobe behind the posts
  FastState firmware = initial_fast_state();   // what the firmware hands the stepper
  FastInputs posted{};                         // what the last tick posted (run off at first)
  bool posted_clear = false;
  Tuning posted_tune = reference.tune;
  int matched = 0, ticks = 0, driven = 0, faults_seen = 0;
  for (int k = 0; k < 300; ++k) {
    if (next_tick(b) == 0) break;
    std::uint16_t code[6];
    for (int i = 0; i < 6; ++i) code[i] = static_cast<std::uint16_t>(b.read(kAdc0 + 4U * i));
    // The C++ step of this strobe, on last tick's posts.
    if (posted_clear) clear_fast_faults(reference);
    reference.tune = posted_tune;
    FastOutputs want{};
    fast_step_built_in(reference, code, posted, want);

    // This tick, as the firmware has it: run from tick 5, a setpoint every ten ticks (an
    // 8 mm move at tick 100, from tick 240 a ramp inwards at 20 mm/s with its negative rate
    // and feed-forward), a gain change at tick 150, a broken pot at ticks 200-205 and a
    // clear at 230.
    FastInputs in{};
    in.run = k >= 5;
    in.has_setpoint = in.run && k % 10 == 0;
    const double ramp_m_s = k >= 240 ? -0.02 : 0.0;
    for (int i = 0; i < 6 && in.has_setpoint; ++i) {
      in.setpoint.target[i] =
          fx::from_double<Position>(0.05 + 0.02 * i + (k >= 100 ? 0.008 : 0.0) + ramp_m_s * (k - 240) * 1e-3);
      in.setpoint.rate[i] = fx::from_double<Velocity>(ramp_m_s);
      in.setpoint.duty_ff[i] = fx::from_double<Duty>(ramp_m_s / 0.036);
    }
    const bool retuned = k == 150;
    if (retuned) {
      firmware.tune.kp = fx::from_double<Kp>(400.0);
      stewart::fastloop::rebase_stall_windows(firmware);
    }
    const bool clear = k == 230;
    FastOutputs got{};
    Stepper::step(&b, firmware, code, in, got, clear, retuned);
    ++ticks;
    if (same_outputs(want, got)) {
      ++matched;
    } else if (ticks - matched <= 3) {
      std::printf(
          "FAIL: tick %d: the stepper's outputs are not the C++ step's (duty0 %d vs %d, position0 %lld vs %lld)\n", k,
          static_cast<int>(got.duty[0].raw()), static_cast<int>(want.duty[0].raw()),
          static_cast<long long>(got.position[0].raw()), static_cast<long long>(want.position[0].raw()));
    }
    for (int i = 0; i < 6; ++i) driven += want.duty[i].raw() != 0;
    faults_seen += want.fault();
    posted = in;
    posted_clear = clear;
    posted_tune = firmware.tune;
    // The legs follow the duties (the fabric's, as the pins carry them); a pot breaks for a while.
    for (int i = 0; i < 6; ++i) {
      leg_m[i] += got.duty[i].to_double() * 0.036 * 1e-3;
      b.adc.value[i] = static_cast<std::uint16_t>(205 + leg_m[i] / 0.2 * 3685 + 0.5);
    }
    if (k >= 200 && k < 206) b.adc.value[3] = 0;
    b.write(kControl, 0);  // no drives: the pins are not what this checks
  }
  std::printf(
      "the image's fabric stepper: %d of %d ticks equal to the C++ step one strobe behind (%d channel-ticks driven, %d "
      "ticks in fault)\n",
      matched, ticks, driven, faults_seen);
  b.check(ticks == 300 && matched == ticks,
          "the firmware's stepper reads exactly the C++ step's outputs, its posts a strobe later");
  b.check(driven > 500 && faults_seen > 0, "the stepper run drove the legs and went through a fault and its clear");
  Stepper::hand_back(&b);
  b.check(b.read(kFlControl) == 0, "hand_back: FL_CONTROL 0, the CPU's duties drive again");
}

}  // namespace

int main(int argc, char** argv) {
  Verilated::commandArgs(argc, argv);
  Bench b;
  for (int c = 0; c < 8; ++c) b.adc.value[c] = 2000;
  registers(b);
  fabric_fast_loop(b);
  pwm_and_watchdog(b);
  adc_and_strobe(b);
  {
    Bench fresh;  // a block just out of reset, as the image finds it
    firmware_stepper(fresh);
    b.passed += fresh.passed;
    b.failed += fresh.failed;
  }
  std::printf("%d passed, %d failed (%llu clocks, %.1f ms of fabric time)\n", b.passed, b.failed,
              static_cast<unsigned long long>(b.now), b.now / 50000.0);
  b.m.final();
  return b.failed == 0 ? 0 : 1;
}
