// The bare-metal Zynq board's own parameters (bsp/zynq): clocks the first-stage boot loader
// sets up and the PL I/O block's settings. SI units unless the name says otherwise.
#pragma once

#include <cstdint>

namespace stewart::params {

struct ZynqBoard {
  std::uint32_t private_timer_hz;  // CPU_6x4x / 2: 666.67 MHz / 2 (docs/hardware.md: CPU/2)
  std::uint32_t uart_ref_hz;       // UART_REF_CLK as the FSBL configures it (assumed)
  std::uint32_t uart_cd;           // baud = ref / (cd * (bdiv + 1))
  std::uint32_t uart_bdiv;
  std::uint32_t pl_clock_hz;  // FCLK0 of the PL I/O block (assumed)
  std::uint32_t pwm_hz;       // L298N PWM frequency
  std::uint32_t watchdog_us;  // drives off this long after the last kick
  // QSPI flash (bsp/zynq/qspi.hpp): a 16 MiB serial NOR on the controller's first chip
  // select, as on the ZedBoard and most Zynq boards (assumed; QEMU's xilinx-zynq-a9 has a
  // Micron N25Q128 there). The parameter store's two slots are its last two 64 KiB sectors,
  // clear of the boot image at its start.
  std::uint32_t qspi_baud_div_code;  // Config BAUD_RATE_DIV: SCLK = QSPI_REF / 2^(code + 1)
  std::uint32_t qspi_flash_bytes;
  std::uint32_t qspi_sector_bytes;
  std::uint32_t qspi_page_bytes;
};

inline constexpr ZynqBoard kZynqBoard{
    333333333,  // 666.67 MHz CPU clock of the Zynq-7010/7020 speed grade -1
    100000000,  // 100 MHz, the Xilinx default for UART_REF_CLK
    18,
    5,         // 100 MHz / (18 * 6) = 925.9 kbaud for 921600 (+0.5 %, well inside 8N1's ~4 %)
    50000000,  // 50 MHz FCLK0: the PL I/O block's clock (bsp/zynq/pl, docs/pl_io.md)
    20000,     // 20 kHz: above hearing, within the L298N's switching (docs/hardware.md)
    3000,      // three missed ticks
    1,         // QSPI_REF 200 MHz (the FSBL's usual setting) / 4 = 50 MHz, within a READ
               //   (0x03) command's limit on the N25Q128 (54 MHz) and the S25FL (50 MHz)
    16U * 1024U * 1024U,
    64U * 1024U,
    256U,
};

}  // namespace stewart::params
