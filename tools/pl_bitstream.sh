#!/usr/bin/env bash
# Builds the PL I/O block's bitstream for the Zybo Z7-10 with Vivado (bsp/zynq/pl/vivado).
#   tools/pl_bitstream.sh [OUT_DIR]      (default build/pl_vivado)
# Vivado is not in Debian and not on this project's CI machines: this stops with a clear
# message where it is missing. docs/pl_io.md has the openXC7 route for a free toolchain.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$root/build/pl_vivado}"
if ! command -v vivado >/dev/null 2>&1; then
  echo "pl_bitstream: vivado is not on PATH (source its settings64.sh first); nothing built" >&2
  exit 1
fi
mkdir -p "$out"
cd "$out"
vivado -mode batch -nojournal -log "$out/vivado.log" -source "$root/bsp/zynq/pl/vivado/build.tcl" -tclargs "$out"
echo "pl_bitstream: load it with make flash-zynq BITSTREAM=$out/pl_io.bit"
