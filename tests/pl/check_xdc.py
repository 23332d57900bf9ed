#!/usr/bin/env python3
"""The Zybo Z7-10 constraints against the block's pins: every pin of pl_io.v that leaves the
chip has exactly one package pin, no package pin is used twice, and every one is on the
Pmod named beside it (Digilent's Zybo Z7 master XDC, Rev. B).

    check_xdc.py PL_IO.V XDC
"""
import re
import sys

# Zybo Z7 Pmods JC, JD, JE: pin number -> package pin.
PMODS = {
    "JC": {1: "V15", 2: "W15", 3: "T11", 4: "T10", 7: "W14", 8: "Y14", 9: "T12", 10: "U12"},
    "JD": {1: "T14", 2: "T15", 3: "P14", 4: "R14", 7: "U14", 8: "U15", 9: "V17", 10: "V18"},
    "JE": {1: "V12", 2: "W16", 3: "J15", 4: "H15", 7: "V13", 8: "U17", 9: "T17", 10: "Y17"},
}
# The pins that go to the PS, not to package pins.
INTERNAL = re.compile(r"^(clk|rst_n|s_axi_\w+|irq_tick)$")


def block_pins(verilog):
    text = open(verilog).read()
    header = text[text.index("module pl_io"):text.index(");")]
    pins = []
    for m in re.finditer(r"\b(input|output)\s+(?:wire\s+|reg\s+)?(?:\[([^\]]+)\]\s*)?(\w+)", header):
        bits = re.fullmatch(r"(\d+):0", m.group(2) or "")
        width = int(bits.group(1)) + 1 if bits else 1
        name = m.group(3)
        if INTERNAL.match(name):
            continue
        pins += [f"{name}[{i}]" for i in range(width)] if width > 1 else [name]
    return pins


def main():
    want = block_pins(sys.argv[1])
    seen, used, errors = {}, {}, []
    rule = re.compile(r"PACKAGE_PIN\s+(\w+).*get_ports\s+\{(\S+)\}\]\s*;#\s*(J[CDE])(\d+)")
    for line in open(sys.argv[2]):
        m = rule.search(line)
        if not m:
            continue
        pin, port, pmod, number = m.group(1), m.group(2), m.group(3), int(m.group(4))
        if PMODS[pmod].get(number) != pin:
            errors.append(f"{port}: {pin} is not {pmod}{number}")
        if port in seen:
            errors.append(f"{port} constrained twice")
        if pin in used:
            errors.append(f"{pin} used by {used[pin]} and {port}")
        seen[port], used[pin] = pin, port
    for p in want:
        if p not in seen:
            errors.append(f"{p} has no package pin")
    for p in seen:
        if p not in want:
            errors.append(f"{p} is not a pin of pl_io")
    if len(want) < 22:
        errors.append(f"only {len(want)} pins found in {sys.argv[1]}: the parser is broken")
    for e in errors:
        print("FAIL", e)
    print(f"{len(want)} pins of pl_io, {len(seen)} constrained: {len(errors)} errors")
    sys.exit(1 if errors else 0)


if __name__ == "__main__":
    main()
