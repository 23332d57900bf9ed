#!/usr/bin/env bash
# Loads a bare-metal image into a Zynq-7000 board's DDR over JTAG with OpenOCD and runs it.
#   make flash-zynq [IMAGE=build/zynq/bin/stewart_fw.elf] [BITSTREAM=pl.bit]
#                   [OPENOCD_INTERFACE=interface/ftdi/digilent-hs1.cfg] [DRY_RUN=1]
# DDR must be up first: boot the board's first-stage boot loader (from SD or QSPI) and let it
# hand over (docs/zynq.md, "Flashing"). BITSTREAM, when given, configures the PL I/O block first.
# DRY_RUN=1 prints the exact command and changes nothing.
set -euo pipefail
image=${IMAGE:-build/zynq/bin/stewart_fw.elf}
interface=${OPENOCD_INTERFACE:-interface/ftdi/digilent-hs1.cfg}
bitstream=${BITSTREAM:-}

if [[ ! -f $image ]]; then
  echo "flash-zynq: no image at $image (make firmware builds it)" >&2
  exit 1
fi
if [[ -n $bitstream && ! -f $bitstream ]]; then
  echo "flash-zynq: no bitstream at $bitstream" >&2
  exit 1
fi
entry=$(arm-none-eabi-readelf -h "$image" | awk '/Entry point address/ {print $4}')
if [[ ! $entry =~ ^0x[0-9a-f]+$ ]]; then
  echo "flash-zynq: cannot read the entry point of $image" >&2
  exit 1
fi

# Both cores halt (they are one SMP target); CPU0 resumes at the entry point, CPU1 parks in
# the image's own startup code once it is released.
cmd=(openocd -f "$interface" -f target/zynq_7000.cfg -c "init" -c "halt")
[[ -n $bitstream ]] && cmd+=(-c "pld load 0 $bitstream")
cmd+=(-c "load_image $image" -c "verify_image $image" -c "resume $entry" -c "shutdown")

if [[ ${DRY_RUN:-0} == 1 ]]; then
  printf '%q ' "${cmd[@]}"
  printf '\n'
  exit 0
fi
exec "${cmd[@]}"
