#!/usr/bin/env bash
# Boots a bare-metal Zynq image in QEMU's xilinx-zynq-a9 machine, prints what it writes on
# UART1 and stops QEMU as soon as a line matches UNTIL (or after TIMEOUT seconds).
#   run_qemu_zynq.sh IMAGE.elf [TIMEOUT_S] [UNTIL_REGEX]
# Exits 0 when UNTIL was seen, 1 otherwise. Under -icount shift=0 the timers count
# instructions, so the image's tick check does not depend on how busy this machine is.
set -u
image=$1
limit=${2:-120}
until=${3:-selftest=}
coproc QEMU { exec timeout "$limit" qemu-system-arm -M xilinx-zynq-a9 -display none \
  -monitor none -serial null -serial stdio -icount shift=0 -kernel "$image" 2>&1; }
status=1
while IFS= read -r line <&"${QEMU[0]}"; do
  printf '%s\n' "$line"
  if [[ $line =~ $until ]]; then status=0; break; fi
done
kill "$QEMU_PID" 2>/dev/null
wait "$QEMU_PID" 2>/dev/null
[ $status -eq 0 ] || echo "run_qemu_zynq: no line matching '$until' within ${limit}s" >&2
exit $status
