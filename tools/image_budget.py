#!/usr/bin/python3
"""What a bare-metal Zynq image needs: worst-case stacks against the reserved ones, DDR and OCM.

    tools/image_budget.py BUILD_DIR IMAGE.elf [--nm arm-none-eabi-nm] [--verbose]

The image runs from DDR (0x00100000 to __image_end: code, data, .bss, translation table and
the System-mode stack) except for the tick's path, which runs from the high OCM
(0xFFFF0000 to __ocm_end, of 0xFE00 bytes: bsp/zynq/zynq.ld). Every function the interrupt
handler can reach must be there: one left in DDR is named, and fails the check (a library
function without a call graph is named too, as a warning: it cannot be placed by name).

Reads GCC's call graphs with stack usage (-fcallgraph-info=su: one .ci file per object
under BUILD_DIR) and follows every call from each stack's entry point:

    sys   zynq_boot: static constructors, main, the slow loop (System mode)
    irq   the IRQ entry frame of startup.S, then zynq_irq: the tick and the UARTs
    abt   zynq_exception: the report of an unexpected exception

Indirect calls are bounded by the deepest function that can be called through a pointer
in these images (the task clock, the fabric fast step and the static constructors); functions without a graph
(newlib and libgcc) by ASSUMED_LEAF bytes, libm's by ASSUMED_LIBM. Recursion or a dynamic frame is an
error: neither has a bound. Prints one line per stack and exits 1 if one does not fit.
"""
import argparse
import os
import re
import subprocess
import sys

# startup.S, _irq: r0-r3, r12, lr (24), fpscr (4), d0-d7 (64), d16-d31 (128), the
# alignment pad and its record (up to 12).
IRQ_ENTRY_BYTES = 24 + 4 + 64 + 128 + 12
# Library functions without a call graph: newlib's string functions and libgcc's division
# push a few registers; libm's argument reduction (k_rem_pio2, behind sin and cos) keeps
# arrays of 20 doubles, so its functions get a generous bound.
ASSUMED_LEAF = 64
ASSUMED_LIBM = 1024
LIBM = {"sin", "cos", "tan", "exp", "log", "pow", "sqrt", "atan2", "asin", "acos", "atan", "remainder", "fmod"}
# Functions called through pointers: the firmware's Clock callbacks and the fabric fast
# step (runtime::FastStepper, bsp/zynq/pl_fast_loop.hpp), the bound of every indirect
# call; and the static constructors, which only zynq_boot calls (from .init_array).
CLOCKS = re.compile(r"(global_now|timer_now|PlFastLoop4step)")
CONSTRUCTORS = re.compile(r"^_GLOBAL__sub_I_")

ROOTS = {"sys": "zynq_boot", "irq": "zynq_irq", "abt": "zynq_exception"}
STACK_SYMBOLS = {  # (bottom, top) symbols from zynq.ld
    "fiq": ("__stack_start", "__fiq_stack_top"),
    "abt": ("__fiq_stack_top", "__abt_stack_top"),
    "irq": ("__abt_stack_top", "__irq_stack_top"),
    "sys": ("__sys_stack_bottom", "__sys_stack_top"),
}

NODE = re.compile(r'node: \{ title: "([^"]+)" label: "([^"]*)"')
EDGE = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')


def plain(title):
    # Local functions are titled "file:symbol"; external references by symbol alone.
    return title.rsplit(":", 1)[-1] if title.startswith("/") else title


def load(build_dir):
    frame, calls, dynamic = {}, {}, set()
    for root, _, files in os.walk(build_dir):
        for f in files:
            if not f.endswith(".ci") or "CompilerId" in root:
                continue
            text = open(os.path.join(root, f)).read()
            for title, label in NODE.findall(text):
                m = re.search(r"\\n(\d+) bytes \((static|dynamic[^)]*)\)", label)
                if m is None:
                    continue  # a reference, not a definition
                key = title
                frame[key] = max(frame.get(key, 0), int(m.group(1)))
                if m.group(2) != "static":
                    dynamic.add(key)
            for src, dst in EDGE.findall(text):
                calls.setdefault(src, set()).add(dst)
    return frame, calls, dynamic


def resolve(name, frame):
    if name in frame:
        return name
    # The complete-object constructor or destructor (C1, D1) is an alias of the base one.
    p = re.sub(r"([CD])1E", r"\g<1>2E", plain(name))
    if p in frame:
        return p
    local = [k for k in frame if plain(k) == p]
    return local[0] if local else None


def worst(root, frame, calls, dynamic, indirect_bound, unknown, reached=None):
    memo, active, via = {}, set(), {}

    def depth(fn):
        key = resolve(fn, frame)
        if fn == "__indirect_call":
            return indirect_bound
        if key is None:
            unknown.add(plain(fn))
            if reached is not None:
                reached.add(plain(fn))
            return ASSUMED_LIBM if plain(fn) in LIBM else ASSUMED_LEAF
        if reached is not None:
            reached.add(plain(key))
        if key in dynamic:
            raise RuntimeError(f"{plain(key)} has a dynamic stack frame: no bound")
        if key in memo:
            return memo[key]
        if key in active:
            raise RuntimeError(f"recursion through {plain(key)}: no bound")
        active.add(key)
        below, deepest = 0, None
        for c in calls.get(key, set()) | calls.get(plain(key), set()):
            d = depth(c)
            if d > below:
                below, deepest = d, c
        active.discard(key)
        memo[key] = frame[key] + below
        via[key] = resolve(deepest, frame) if deepest else None
        return memo[key]

    total = depth(root)
    path, k = [], resolve(root, frame)
    while k is not None and len(path) < 40:
        path.append(f"{plain(k)} ({frame[k]})")
        k = via.get(k)
    return total, path


IMAGE_BASE = 0x00100000
DDR_BYTES = 255 * 1024 * 1024
OCM_BASE = 0xFFFF0000
OCM_BYTES = 0xFE00


def symbols(elf, nm):
    out = subprocess.run([nm, elf], capture_output=True, text=True, check=True).stdout
    addr = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 3:
            addr[parts[2]] = int(parts[0], 16)
    return addr


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("build_dir")
    ap.add_argument("elf")
    ap.add_argument("--nm", default="arm-none-eabi-nm")
    ap.add_argument("--verbose", action="store_true", help="print each stack's deepest path")
    a = ap.parse_args(argv[1:])
    frame, calls, dynamic = load(a.build_dir)
    if not frame:
        print(f"image_budget: no call graphs under {a.build_dir} (built with -fcallgraph-info=su?)", file=sys.stderr)
        return 1
    addr = symbols(a.elf, a.nm)
    sizes = {k: addr[t] - addr[b] for k, (b, t) in STACK_SYMBOLS.items()}
    unknown = set()
    try:
        clocks = [k for k in frame if CLOCKS.search(plain(k))]
        indirect_bound = max((worst(k, frame, calls, dynamic, 0, unknown)[0] for k in clocks), default=0)
        boot = resolve(ROOTS["sys"], frame)
        if boot is not None:
            calls.setdefault(boot, set()).update(k for k in frame if CONSTRUCTORS.search(plain(k)))
        ok = True
        tick_reached = set()
        for stack, root in ROOTS.items():
            if resolve(root, frame) is None:
                print(f"stack {stack}: entry point {root} not found in the call graphs")
                ok = False
                continue
            need, path = worst(root, frame, calls, dynamic, indirect_bound, unknown,
                               tick_reached if stack == "irq" else None)
            if stack == "irq":
                need += IRQ_ENTRY_BYTES
            have = sizes[stack]
            fits = need <= have
            ok &= fits
            print(f"stack {stack:<4} worst case {need:>6} bytes of {have:>6} reserved "
                  f"({100.0 * need / have:.0f} %) from {root}{'' if fits else '  DOES NOT FIT'}")
            if a.verbose or not fits:
                print("  deepest path: " + " > ".join(path))
    except RuntimeError as e:
        print(f"image_budget: {e}", file=sys.stderr)
        return 1
    image = addr["__image_end"] - IMAGE_BASE
    ocm = addr["__ocm_end"] - OCM_BASE
    fits_ocm = ocm <= OCM_BYTES
    ok &= fits_ocm and image <= DDR_BYTES
    print(f"DDR {image} bytes from 0x{IMAGE_BASE:08x}: code, data, translation table and the System stack")
    print(f"OCM {ocm} bytes of the {OCM_BYTES} at 0x{OCM_BASE:08x} ({100.0 * ocm / OCM_BYTES:.0f} %): "
          f"the tick's code and data, the IRQ, FIQ and abort stacks{'' if fits_ocm else '  DOES NOT FIT'}")
    in_ddr = sorted(f for f in tick_reached if f in addr and not OCM_BASE <= addr[f] < OCM_BASE + OCM_BYTES)
    no_graph = sorted(f for f in tick_reached if f not in addr or f in unknown)
    if in_ddr:
        ok = False
        print(f"tick path: {len(in_ddr)} of {len(tick_reached)} functions the interrupt reaches are in DDR, "
              f"not the OCM: {', '.join(in_ddr)}")
    else:
        print(f"tick path: all {len(tick_reached)} functions the interrupt reaches are in the OCM"
              + (f" (library, placed by the linker: {', '.join(no_graph)})" if no_graph else ""))
    if unknown:
        print(f"(no call graph, assumed {ASSUMED_LIBM} bytes for libm and {ASSUMED_LEAF} for the rest: "
              f"{', '.join(sorted(unknown))})")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
