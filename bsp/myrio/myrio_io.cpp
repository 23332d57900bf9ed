#include "myrio_io.hpp"

#include <time.h>

#include "params/board_myrio.hpp"
#include "params/fastloop.hpp"

namespace stewart::bsp::myrio {
namespace {

constexpr const params::MyRioBoard& kBoard = params::kMyRioBoard;
constexpr int kReadyPoll_ms = 10;
constexpr std::uint8_t kDirectionLines = 0x3F;  // DIO 0-5 of each connector: outputs; 6-7 inputs

}  // namespace

void MyRioIo::write_u16(std::uint32_t reg, std::uint16_t v) noexcept {
  if (!fpga_.write_u16(reg, v)) ++io_errors_;
}
void MyRioIo::write_u8(std::uint32_t reg, std::uint8_t v) noexcept {
  if (!fpga_.write_u8(reg, v)) ++io_errors_;
}

bool MyRioIo::start(const char* library, const char* bitfile, const char*& error) noexcept {
  if (!fpga_.open(library, bitfile, kBoard.signature, kBoard.resource, kBoard.open_no_run, error)) return false;
  bool ready = false;
  for (int waited = 0; waited <= kBoard.sysrdy_timeout_ms && !(fpga_.read_bool(kBoard.sysrdy, ready) && ready);
       waited += kReadyPoll_ms) {
    const timespec poll{0, kReadyPoll_ms * 1'000'000L};
    nanosleep(&poll, nullptr);
  }
  if (!ready) {
    error = "the FPGA personality did not report SYSRDY within 5 s of NiFpga_Run";
    fpga_.close();
    return false;
  }
  started_ = true;
  drives_off();
  write_u8(kBoard.dio_a_dir, kDirectionLines);
  write_u8(kBoard.dio_b_dir, kDirectionLines);
  // Whole: PWM 0-2 on their pins and every other function of the connector (SPI, encoder,
  // I2C) off, whatever the register held, so DIO 0-7 are the direction lines they are wired as.
  write_u8(kBoard.sysselect_a, kBoard.sysselect_pwm_bits);
  write_u8(kBoard.sysselect_b, kBoard.sysselect_pwm_bits);
  for (const params::MyRioPwm& p : kBoard.pwm) {
    write_u8(p.cnfg, kBoard.pwm_cnfg_enabled);
    write_u8(p.cs, kBoard.pwm_cs_div1);
    write_u16(p.max, kBoard.pwm_max);
    write_u16(p.cmp, 0);
  }
  if (io_errors_ != 0) {
    error = "configuring the PWM channels and direction lines failed";
    stop();
    return false;
  }
  return true;
}

std::uint16_t MyRioIo::compare_value(std::int32_t duty_q15) noexcept {
  const std::uint32_t mag = static_cast<std::uint32_t>(duty_q15 < 0 ? -duty_q15 : duty_q15);
  // |duty| of 32768 is the whole period of MAX + 1 counts. NI's PWM.c: the output is set
  // as the counter wraps to 0 and cleared when it equals CMP, so CMP = MAX + 1 (never
  // reached) would hold it high; that rests on the counter never passing MAX, which only
  // the bench shows, so CMP stays within 0..MAX: the top duty is 1999/2000 (a 50 ns low
  // pulse in 50 us, shorter than the L298N's switching times).
  const std::uint32_t cmp = mag * (kBoard.pwm_max + 1U) / 32768U;
  return static_cast<std::uint16_t>(cmp > kBoard.pwm_max ? kBoard.pwm_max : cmp);
}

void MyRioIo::read_codes(std::uint16_t codes[6]) noexcept {
  for (int i = 0; i < 6; ++i) {
    std::uint16_t v = 0;
    if (!fpga_.read_u16(kBoard.ai[i], v)) {
      ++io_errors_;
      v = 0;
    }
    // A 12-bit converter's code past its top is not a code: clamped to the top (which the
    // firmware's open-pot check sees), not wrapped round to a small one by a mask.
    codes[i] = v > params::kFastLoop.adc_max_code ? static_cast<std::uint16_t>(params::kFastLoop.adc_max_code) : v;
  }
}

void MyRioIo::apply(const runtime::TickOutputs& out) noexcept {
  std::uint8_t dir[2] = {0, 0};
  for (int i = 0; i < 6; ++i) {
    const int d = out.drives_enabled ? out.duty_q15[i] : 0;
    write_u16(kBoard.pwm[i].cmp, compare_value(d));
    if (d != 0) dir[i / 3] = static_cast<std::uint8_t>(dir[i / 3] | (1U << direction_line(i, d)));
  }
  write_u8(kBoard.dio_a_out, dir[0]);
  write_u8(kBoard.dio_b_out, dir[1]);
}

runtime::TickOutputs MyRioIo::tick(runtime::Firmware& fw, bool drives_allowed) noexcept {
  runtime::TickInputs in{};
  read_codes(in.adc_code);
  runtime::TickOutputs out = fw.on_tick(in);
  if (!drives_allowed) out.drives_enabled = false;
  apply(out);
  return out;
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
