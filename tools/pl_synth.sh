#!/usr/bin/env bash
# Synthesises the PL I/O block (bsp/zynq/pl) for the Zynq-7010 with Yosys's synth_xilinx
# and prints what it takes against the part's totals. Fails when the design does not
# synthesise, or when it would not fit.
#   tools/pl_synth.sh [WORKDIR]
# Place and route and the bitstream need Vivado (docs/pl_io.md); this is the check that
# the RTL is synthesisable logic for a 7-series part, and its size.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
work="${1:-$root/build/pl_synth}"
mkdir -p "$work"
pl="$root/bsp/zynq/pl"
yosys -q -l "$work/yosys.log" -p "
  read_verilog -defer -I$pl $pl/pl_io.v $pl/pl_io_pwm.v $pl/pl_io_adc.v $pl/pl_io_watchdog.v \
    $pl/pl_io_fastloop.v $pl/pl_fastloop.v
  synth_xilinx -top pl_io -family xc7 -flatten -noiopad
  opt_merge -share_all
  opt_clean
  tee -q -o $work/stat.txt stat
  write_json $work/pl_io.json"
python3 - "$work/stat.txt" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
cells = {m.group(2): int(m.group(1)) for m in re.finditer(r"^\s+(\d+)\s+(\S+)\s*$", text, re.M)}
if not cells:  # yosys 0.23's layout: "     CELLTYPE    COUNT"
    cells = {m.group(1): int(m.group(2)) for m in re.finditer(r"^\s+(\$?\w+)\s+(\d+)\s*$", text, re.M)}
def count(prefixes):
    return sum(n for c, n in cells.items() if any(c.startswith(p) for p in prefixes))
# xc7z010 (Zynq-7010) programmable logic: 17,600 LUTs, 35,200 flip-flops, 80 DSP48E1,
# 60 36 Kb block RAMs (Xilinx DS190).
# Yosys leaves inverters as INV cells; Vivado folds most into the LUTs they feed, so the LUT
# figure counts them too (an upper bound). synth_xilinx gives every flip-flop's synchronous
# reset its own inverter of rst_n; opt_merge -share_all (above) makes that one, as Vivado has it.
# Of the 17,600 LUTs, 6,000 are in SLICEMs and can be distributed RAM (DS190). No I/O buffers: the block sits inside the PS
# wrapper, behind GP0 (-noiopad).
# Distributed RAM (the fast loop's channel records) takes LUTs of SLICEMs: four per
# RAM32M, one per RAM32X1D / RAM64X1D half.
lutram = 4 * count(["RAM32M", "RAM64M"]) + 2 * count(["RAM32X1D", "RAM64X1D"]) + count(["RAM32X1S", "RAM64X1S"])
rows = [
    ("LUTs, logic (with INV)", count(["LUT", "INV"]), 17600),
    ("LUTs as RAM", lutram, 6000),
    ("LUTs in all", count(["LUT", "INV"]) + lutram, 17600),
    ("flip-flops", count(["FD"]), 35200),
    ("DSP48E1", count(["DSP48"]), 80),
    ("block RAM (36 Kb)", count(["RAMB36"]) + 0.5 * count(["RAMB18"]), 60),
    ("carry chains (CARRY4)", count(["CARRY4"]), 4400),
]
print("PL I/O block, Yosys synth_xilinx for the xc7z010:")
print(f"{'resource':24s} {'used':>8s} {'of':>8s} {'share':>7s}")
fits = True
for name, used, total in rows:
    print(f"{name:24s} {used:8g} {total:8d} {100.0 * used / total:6.1f} %")
    fits = fits and used <= total
if count(["LUT"]) == 0 or count(["FD"]) == 0:
    sys.exit("pl_synth: no LUTs or flip-flops in the netlist: synthesis went wrong")
if not fits:
    sys.exit("pl_synth: the design does not fit the xc7z010")
PY
