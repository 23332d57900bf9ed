#include "myrio_io.hpp"

#include <time.h>

#include "params/board_myrio.hpp"

namespace stewart::bsp::myrio {
namespace {

constexpr const params::MyRioBoard& kBoard = params::kMyRioBoard;
constexpr int kReadyPolls = 100;  // 10 ms apart: a second for the personality to start
constexpr std::uint8_t kDirectionLines = 0x3F;  // DIO 0-5 of each connector

}  // namespace

void MyRioIo::write_u16(std::uint32_t reg, std::uint16_t v) noexcept {
  if (!fpga_.write_u16(reg, v)) ++io_errors_;
}
void MyRioIo::write_u8(std::uint32_t reg, std::uint8_t v) noexcept {
  if (!fpga_.write_u8(reg, v)) ++io_errors_;
}

bool MyRioIo::start(const char* library, const char* bitfile, const char*& error) noexcept {
  if (!fpga_.open(library, bitfile, kBoard.signature, kBoard.resource, error)) return false;
  bool ready = false;
  for (int i = 0; i < kReadyPolls && !(fpga_.read_bool(kBoard.sysrdy, ready) && ready); ++i) {
    const timespec ten_ms{0, 10'000'000};
    nanosleep(&ten_ms, nullptr);
  }
  if (!ready) {
    error = "the FPGA personality did not report SYSRDY within 1 s";
    return false;
  }
  started_ = true;
  drives_off();
  write_u8(kBoard.dio_a_dir, kDirectionLines);
  write_u8(kBoard.dio_b_dir, kDirectionLines);
  for (std::uint32_t sel : {kBoard.sysselect_a, kBoard.sysselect_b}) {
    std::uint8_t v = 0;
    if (!fpga_.read_u8(sel, v)) ++io_errors_;
    write_u8(sel, static_cast<std::uint8_t>(v | kBoard.sysselect_pwm_bits));
  }
  for (const params::MyRioPwm& p : kBoard.pwm) {
    write_u8(p.cnfg, kBoard.pwm_cnfg_enabled);
    write_u8(p.cs, kBoard.pwm_cs_div1);
    write_u16(p.max, kBoard.pwm_max);
    write_u16(p.cmp, 0);
  }
  if (io_errors_ != 0) {
    error = "configuring the PWM channels and direction lines failed";
    return false;
  }
  return true;
}

void MyRioIo::read_codes(std::uint16_t codes[6]) noexcept {
  for (int i = 0; i < 6; ++i) {
    std::uint16_t v = 0;
    if (!fpga_.read_u16(kBoard.ai[i], v)) {
      ++io_errors_;
      v = 0;
    }
    codes[i] = static_cast<std::uint16_t>(v & 0x0FFFU);
  }
}

void MyRioIo::apply(const runtime::TickOutputs& out) noexcept {
  std::uint8_t dir[2] = {0, 0};
  for (int i = 0; i < 6; ++i) {
    const int d = out.drives_enabled ? out.duty_q15[i] : 0;
    const std::uint32_t mag = static_cast<std::uint32_t>(d < 0 ? -d : d);
    // |duty| of 32768 is the whole period (MAX + 1 counts).
    const auto cmp = static_cast<std::uint16_t>(mag * (kBoard.pwm_max + 1U) / 32768U);
    write_u16(kBoard.pwm[i].cmp, cmp);
    const int bit = 2 * (i % 3);
    if (d > 0) dir[i / 3] = static_cast<std::uint8_t>(dir[i / 3] | (1U << bit));
    if (d < 0) dir[i / 3] = static_cast<std::uint8_t>(dir[i / 3] | (1U << (bit + 1)));
  }
  write_u8(kBoard.dio_a_out, dir[0]);
  write_u8(kBoard.dio_b_out, dir[1]);
}

void MyRioIo::drives_off() noexcept {
  if (!started_) return;
  for (const params::MyRioPwm& p : kBoard.pwm) write_u16(p.cmp, 0);
  write_u8(kBoard.dio_a_out, 0);
  write_u8(kBoard.dio_b_out, 0);
}

void MyRioIo::leds(std::uint8_t bits) noexcept {
  if (started_) write_u8(kBoard.leds, bits);
}

void MyRioIo::stop() noexcept {
  drives_off();
  leds(0);
  started_ = false;
  fpga_.close();
}

}  // namespace stewart::bsp::myrio
