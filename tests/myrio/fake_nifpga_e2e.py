#!/usr/bin/python3
"""The myRIO binary under qemu-arm on a stand-in for NI's libNiFpga.so (fake_nifpga.c), which
logs every call and register access. Checked against NI's own code (NiFpga.c, MyRio.c,
PWM.c, DIO.c and NiFpga_MyRio1900Fpga30.h, whose offsets are typed below from docs/hardware.md,
not read from the firmware's parameters):

- start-up: Open with NoRun, Reset, Run, then SYSRDY polled; nothing asks the library for
  NiFpgaDll_Initialize or NiFpgaDll_Finalize, and a library without them starts the same;
- the select registers are written whole (a personality whose select registers come up
  with the SPI bits set ends with PWM only), the direction lines and the PWM channels set
  as NI's examples set them, and every output off after SIGTERM, then Close;
- the timing message: stewartctl reads the tick lateness the board measured;
- the refusals: SYSRDY never set (5 s, then a message and the session closed), a bitfile
  whose signature does not match;
- stewart_fw --check: what it writes to each leg's registers, the pot and IMU reports, a
  reversed motor, an AI code above 4095, Ctrl-C at a question and during a pulse, and an
  FPGA write that fails during a pulse: every output off each time.
"""
import argparse
import os
import pty
import re
import select
import signal
import struct
import subprocess
import sys
import tempfile
import threading
import time
import tty

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from ports import free_port  # noqa: E402

# NI's offsets (NiFpga_MyRio1900Fpga30.h; docs/hardware.md).
AI = [0x18252, 0x18242, 0x1823E, 0x1823A, 0x1822E, 0x1822A]
PWM_CNFG = [0x180FA, 0x180E6, 0x180D2, 0x180BE, 0x180AA, 0x18096]
PWM_CS = [0x180F2, 0x180DE, 0x180CA, 0x180B6, 0x180A2, 0x1808E]
PWM_MAX = [0x180EE, 0x180DA, 0x180C6, 0x180B2, 0x1809E, 0x1808A]
PWM_CMP = [0x180FE, 0x180EA, 0x180D6, 0x180C2, 0x180AE, 0x1809A]
DIOA_DIR, DIOA_OUT, DIOB_DIR, DIOB_OUT = 0x181AA, 0x18196, 0x18186, 0x1817E
SYSSELECTA, SYSSELECTB, SYSRDY, LEDS = 0x1801A, 0x18016, 0x1801E, 0x18172
SIGNATURE = "4FD386524972B31E3A4E27BD3AEC7690"
BITFILE = "/var/local/natinst/bitfiles/NiFpga_MyRio1900Fpga30.lvbitx"
# PWM.c / the personality: CNFG bit 2 enables (not inverted), CS 1 = 40 MHz undivided,
# 40 MHz / (MAX + 1) = 20 kHz; SYSSELECT bits 2-4 route PWM 0-2 to their pins.
PWM_SELECT = 0x1C

failures = 0


def check(ok, what, detail=""):
    global failures
    print(("ok   " if ok else "FAIL ") + what + ("" if ok or not detail else f"\n     {detail}"), flush=True)
    if not ok:
        failures += 1


def parse_log(path):
    """Each call as (name, reg, value, status); Open/Reset/Run/Close with reg None."""
    calls = []
    with open(path) as f:
        for line in f:
            line = line.strip()
            m = re.match(r"(Read\w+) 0x([0-9A-F]+) -> (-?\d+) value=0x([0-9A-F]+)", line)
            if m:
                calls.append((m[1], int(m[2], 16), int(m[4], 16), int(m[3])))
                continue
            m = re.match(r"(Write\w+) 0x([0-9A-F]+) 0x([0-9A-F]+) -> (-?\d+)", line)
            if m:
                calls.append((m[1], int(m[2], 16), int(m[3], 16), int(m[4])))
                continue
            m = re.match(r"(\w+)(.*) -> (-?\d+)", line)
            if m:
                calls.append((m[1], None, m[2].strip(), int(m[3])))
    return calls


def final_writes(calls):
    """The value each register was last written with (successful writes only)."""
    last = {}
    for name, reg, value, status in calls:
        if name.startswith("Write") and status == 0:
            last[reg] = value
    return last


def first(calls, pred):
    for i, c in enumerate(calls):
        if pred(c):
            return i
    return None


def outputs_off(calls, what):
    last = final_writes(calls)
    on = {f"0x{r:05X}": v for r, v in last.items() if r in PWM_CMP + [DIOA_OUT, DIOB_OUT] and v != 0}
    check(not on, f"{what}: every PWM compare value and direction line written 0 last", f"still on: {on}")
    close = first(calls, lambda c: c[0] == "Close")
    check(close is not None and "attribute=0" in calls[close][2], f"{what}: the session closed with attribute 0 (NI resets the VI)")


def hfi_frame(stamp, values):
    long_frame = len(values) == 9
    body = bytes([0xAA, 0x55, 0x2C if long_frame else 0x14]) + bytes(4) + struct.pack("<I", stamp)
    body += b"".join(struct.pack("<f", v) for v in values)
    crc = 0xFFFF
    for b in body[2:]:
        crc ^= b
        for _ in range(8):
            crc = (crc >> 1) ^ 0xA001 if crc & 1 else crc >> 1
    return body + struct.pack("<H", crc)


class FakeImu:
    """A pty that sends HFI-A9 frames at ~150 Hz (one Euler, one gyro frame per 13.3 ms)."""

    def __init__(self):
        self.master, slave = pty.openpty()
        tty.setraw(slave)  # no echo, no line editing before the firmware sets it raw itself
        self.path = os.ttyname(slave)
        self.slave = slave
        self.stop = False
        self.thread = threading.Thread(target=self.run, daemon=True)
        self.thread.start()

    def run(self):
        k = 0
        while not self.stop:
            try:
                os.write(self.master, hfi_frame(k, [0.1, -0.2, 30.0]) + hfi_frame(k, [0.0] * 6 + [0.2, 0.0, 0.4]))
            except OSError:
                return
            k += 1
            time.sleep(1 / 75)

    def close(self):
        self.stop = True
        self.thread.join(1)
        os.close(self.master)
        os.close(self.slave)


class Run:
    def __init__(self, args, tmp, name, lib, env=None, fw_args=(), stdin=subprocess.DEVNULL, lock="fpga.lock"):
        self.log = os.path.join(tmp, f"{name}.calls")
        e = dict(os.environ, FAKE_NIFPGA_LOG=self.log, **(env or {}))
        self.p = subprocess.Popen(["qemu-arm", "-L", args.runtime, args.binary, "--fpga-lib", f"{args.fakes}/{lib}/libNiFpga.so",
                                   "--lock", os.path.join(tmp, lock), *fw_args], env=e, stdin=stdin, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                  bufsize=1)
        self.out = []

    def read_until(self, pattern, timeout):
        """stdout lines until one matches; the match, or None."""
        end = time.time() + timeout
        while time.time() < end:
            r, _, _ = select.select([self.p.stdout], [], [], 0.2)
            if not r:
                if self.p.poll() is not None:
                    return None
                continue
            line = self.p.stdout.readline()
            if not line:
                return None
            self.out.append(line)
            m = re.search(pattern, line)
            if m:
                return m
        return None

    def send(self, text):
        self.p.stdin.write(text)
        self.p.stdin.flush()

    def interrupt(self, timeout=60):
        """SIGINT, as Ctrl-C at a terminal: stdin stays open until the process has gone (closing
        it at once would race the signal with an end of input)."""
        self.p.send_signal(signal.SIGINT)
        try:
            self.p.wait(timeout)
        except subprocess.TimeoutExpired:
            pass
        return self.finish()

    def finish(self, timeout=60):
        if self.p.stdin is not None and self.p.stdin.closed:
            self.p.stdin = None
        try:
            out, err = self.p.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.p.kill()
            out, err = self.p.communicate()
        self.out.append(out or "")
        self.stdout = "".join(self.out)
        self.stderr = err or ""
        return self.p.returncode

    def calls(self):
        return parse_log(self.log) if os.path.exists(self.log) else []


def test_start_and_stop(args, tmp, imu):
    port = free_port()
    run = Run(args, tmp, "run", "without_init_fini",
              env={"FAKE_NIFPGA_DEFAULTS": f"{SYSSELECTA}=0x03,{SYSSELECTB}=0x03"},
              fw_args=["--imu", imu.path, "--params", os.path.join(tmp, "params.bin"), "--link-port", str(port), "--insecure"])
    timing = None
    try:
        time.sleep(2.0)
        # A bench check while the firmware runs would reset the FPGA under it: refused.
        other = check_run(args, tmp, "check_while_running", imu)
        other.send("off\n")
        rc_other = other.finish()
        check(rc_other == 1 and "another stewart_fw holds the FPGA" in other.stdout and not other.calls(),
              "--check refuses while the firmware holds the FPGA, and never opens it", other.stdout[-600:])
        if os.path.exists(args.stewartctl):
            r = subprocess.run([args.stewartctl, "--udp", f"127.0.0.1:{port}", "--unsigned", "--timeout", "10", "timing"],
                               capture_output=True, text=True, timeout=60)
            timing = r
        else:
            print(f"skip the timing check: no {args.stewartctl} (build the host preset first)")
        time.sleep(0.5)
    finally:
        run.p.send_signal(signal.SIGTERM)
        rc = run.finish()
    calls = run.calls()
    check(rc == 0, "the firmware stops cleanly on SIGTERM", run.stderr[-2000:])
    check("stopped, drives off" in run.stderr and "tick lateness p99 <=" in run.stderr,
          "it says the drives are off and how late its tick woke", run.stderr[-500:])
    names = [c[0] for c in calls]
    check(names[:3] == ["Open", "Reset", "Run"], "Open, then Reset, then Run, as NI's MyRio_Open", str(names[:5]))
    if calls:
        check("attribute=1" in calls[0][2] and f"signature={SIGNATURE}" in calls[0][2] and f"bitfile={BITFILE}" in calls[0][2]
              and "resource=RIO0" in calls[0][2], "Open with NoRun, NI's signature, RIO0 and the bitfile in NI's folder",
              calls[0][2])
    rdy = first(calls, lambda c: c[0] == "ReadBool" and c[1] == SYSRDY)
    sel = first(calls, lambda c: c[0] == "WriteU8" and c[1] == SYSSELECTA)
    check(rdy is not None and rdy == 3, "SYSRDY is read right after Run")
    check(sel is not None and rdy is not None and sel > rdy, "nothing is configured before SYSRDY")
    check(not any(c[0] == "ReadU8" and c[1] in (SYSSELECTA, SYSSELECTB) for c in calls),
          "the select registers are never read back to be ORed into")
    last = final_writes(calls)
    check(last.get(SYSSELECTA) == PWM_SELECT and last.get(SYSSELECTB) == PWM_SELECT,
          "both select registers end with PWM 0-2 only, though they came up with the SPI bits set",
          f"A 0x{last.get(SYSSELECTA, 0):X}, B 0x{last.get(SYSSELECTB, 0):X}")
    check(last.get(DIOA_DIR) == 0x3F and last.get(DIOB_DIR) == 0x3F, "DIO 0-5 of each connector are outputs")
    for i in range(6):
        got = (last.get(PWM_CNFG[i]), last.get(PWM_CS[i]), last.get(PWM_MAX[i]))
        check(got == (0x04, 0x01, 1999), f"PWM {i}: CNFG 0x04, CS 1, MAX 1999 (20 kHz) at NI's offsets", str(got))
    reads = {c[1] for c in calls if c[0] == "ReadU16"}
    check(set(AI) <= reads, "the six pots are read at NI's AI offsets")
    check(not any(c[3] != 0 for c in calls if c[0] not in ("Run",)), "no call failed",
          str([c for c in calls if c[3] != 0][:3]))
    outputs_off(calls, "after SIGTERM")
    if timing is not None:
        check(timing.returncode == 0 and re.search(r"tick late\s+p50 <= \d+ us\s+p99 <= \d+ us\s+max [\d.]+ us\s+\(\d+ ticks\)",
                                                   timing.stdout) is not None,
              "stewartctl timing reads the lateness the board measured", timing.stdout + timing.stderr)
        check(re.search(r"slow step\s+p50 <= \d+ us", timing.stdout) is not None, "and the slow step's run time")


def test_optional_symbols(args, tmp, imu):
    run = Run(args, tmp, "init_fini", "with_init_fini", fw_args=["--imu", imu.path, "--params", os.path.join(tmp, "p2.bin"),
                                                                  "--link-port", str(free_port())])
    time.sleep(1.5)
    run.p.send_signal(signal.SIGTERM)
    rc = run.finish()
    calls = run.calls()
    check(rc == 0, "a library that also exports Initialize and Finalize starts the same", run.stderr[-1000:])
    check(not any(c[0] in ("Initialize", "Finalize") for c in calls), "and neither is called (NI's wrapper never calls them)")


def test_refusals(args, tmp, imu):
    t0 = time.time()
    run = Run(args, tmp, "sysrdy", "without_init_fini", env={"FAKE_NIFPGA_SYSRDY": "never"},
              fw_args=["--imu", imu.path, "--params", os.path.join(tmp, "p3.bin")])
    rc = run.finish()
    took = time.time() - t0
    check(rc == 1 and "did not report SYSRDY within 5 s" in run.stderr, "no SYSRDY: a message and exit 1", run.stderr)
    check(took >= 5.0, f"after waiting 5 s for it, as NI does ({took:.1f} s)")
    calls = run.calls()
    check(any(c[0] == "Close" for c in calls), "the session is closed")
    check(not any(c[0].startswith("Write") for c in calls), "and nothing was written")

    run = Run(args, tmp, "signature", "without_init_fini", env={"FAKE_NIFPGA_OPEN_STATUS": "-63106"},
              fw_args=["--imu", imu.path, "--params", os.path.join(tmp, "p4.bin")])
    rc = run.finish()
    check(rc == 1 and "NiFpga_Open failed: status -63106" in run.stderr and "signature" in run.stderr,
          "a bitfile of another personality: the status and what it means", run.stderr)


CHECK_LOG = None


def check_run(args, tmp, name, imu, env=None, lateness="1"):
    return Run(args, tmp, name, "without_init_fini", env=env, stdin=subprocess.PIPE,
               fw_args=["--check", "--imu", imu.path, "--log", os.path.join(tmp, f"{name}.log"), "--lateness-s", lateness])


def pulses(calls):
    """Each drive of a leg: (leg, compare value, direction byte) as written, with what
    was on at the same time."""
    state = {r: 0 for r in PWM_CMP + [DIOA_OUT, DIOB_OUT]}
    seen = []
    overlaps = 0
    for name, reg, value, status in calls:
        if not name.startswith("Write") or status != 0 or reg not in state:
            continue
        state[reg] = value
        on = [i for i in range(6) if state[PWM_CMP[i]] != 0]
        if len(on) > 1:
            overlaps += 1
        if reg in (DIOA_OUT, DIOB_OUT) and value != 0 and on:
            seen.append((on[0], state[PWM_CMP[on[0]]], reg, value))
    return seen, overlaps


def test_check(args, tmp, imu):
    run = check_run(args, tmp, "check", imu, lateness="2")
    answers = "off\non\n" + "\ny\n" * 12
    run.send(answers)
    rc = run.finish(timeout=240)
    out = run.stdout
    check(rc in (0, 1) and "RESULT:" in out, "--check runs to its result", out[-3000:] + run.stderr[-1000:])
    fails = [l for l in out.splitlines() if "FAIL" in l and "RESULT" not in l and "1 kHz" not in l]
    check(not fails, "every step passes (the tick's verdict is qemu's and not judged here)", "\n".join(fails))
    check(len(re.findall(r"leg \d pot \(AI [AB]\d\): code [\d.]+ .*: plausible", out)) == 6, "six pots read as plausible")
    check(len(re.findall(r"pot changed by \+[\d.]+ codes .*: moved the expected way", out)) == 6 and
          len(re.findall(r"pot changed by -[\d.]+ codes .*: moved the expected way", out)) == 6,
          "each leg's pot follows its pulse out and back")
    check(re.search(r"\d+ frames \(\d+ gyro/accel, \d+ Euler\) = \d+ frames/s, 0 CRC errors.*: ok", out) is not None,
          "the IMU is read: frames, rate, CRC errors")
    check(re.search(r"wake-up lateness: p50 [\d.]+ us, p99 [\d.]+ us, max [\d.]+ us", out) is not None and
          "lateness histogram:" in out and re.search(r"(meets|does NOT meet) the 1 kHz loop", out) is not None,
          "the tick's lateness: p50, p99, max, the histogram and a verdict")
    with open(os.path.join(tmp, "check.log")) as f:
        log = f.read()
    check(all(s in log for s in ("> 1. Is the motor supply OFF?", "output: PWM A0 compare 500 of 2000", "RESULT:")),
          "the log has the answers, the outputs and the result, timestamped",
          log[:500])
    calls = run.calls()
    seen, overlaps = pulses(calls)
    want = []
    for leg in range(6):
        for sign in (1, -1):
            bit = 2 * (leg % 3) + (0 if sign > 0 else 1)
            want.append((leg, 500, DIOA_OUT if leg < 3 else DIOB_OUT, 1 << bit))
    check(seen == want, "each test drives one leg: its PWM at 500/2000 (25 %) and IN1 (out) or IN2 (back) alone, at NI's offsets",
          f"{seen}")
    check(overlaps == 0, "never two legs at once")
    outputs_off(calls, "--check")


def test_check_findings(args, tmp, imu):
    # Leg 3's motor reversed, leg 5 near the top of its pot, leg 6's converter code above
    # 4095 (clamped, implausible: its direction tests are skipped, so 10 tests are asked).
    run = check_run(args, tmp, "findings", imu, env={"FAKE_NIFPGA_REVERSED": "2",
                                                    "FAKE_NIFPGA_AI": "2000,2000,2000,2000,4040,4200"})
    run.send("off\non\n" + "\ny\n" * 4 + "\nn\n" + "\ny\n" * 5)
    rc = run.finish(timeout=240)
    out = run.stdout
    check(rc == 1, "--check fails when something is wrong", out[-2000:])
    check(re.search(r"leg 6 pot \(AI B1\): code 4095\.0 .*top rail", out) is not None,
          "an AI code above 4095 reads as 4095 and is implausible (clamped, not masked to 104)")
    check(re.search(r"leg 3 pot changed by -[\d.]+ codes .*OTHER way", out) is not None, "a reversed motor is named")
    check("NOT CONFIRMED: leg 3 RETRACT" in out or "NOT CONFIRMED: leg 3 EXTEND" in out, "a 'no' is recorded")
    check(re.search(r"leg 5 pot reached 405\d, the end of its range: stopping the pulse", out) is not None and
          re.search(r"output: off after ([0-9]|[0-9][0-9]|1[0-9][0-9]) ms", out) is not None,
          "a pulse stops early when its pot reaches the end of its range")
    check("SKIPPED leg 6: its pot reads implausibly" in out and "3.6a" not in out,
          "a leg whose pot is implausible is not driven")
    check(final_writes(run.calls()).get(PWM_CMP[5], 0) == 0 and
          not any(c[0] == "WriteU16" and c[1] == PWM_CMP[5] and c[2] != 0 for c in run.calls()), "its PWM never left 0")
    outputs_off(run.calls(), "--check with findings")


def test_check_stops(args, tmp, imu):
    # Ctrl-C at a question.
    run = check_run(args, tmp, "sigint_question", imu)
    run.send("off\non\n\ny\n")
    m = run.read_until(r"leg 1 pot changed by", 120)
    check(m is not None, "the check reaches the second test", "".join(run.out)[-1500:])
    time.sleep(1.0)  # the 'y' is taken; it waits at 3.1b
    rc = run.interrupt()
    check(rc == 130 and "STOPPED by a signal" in run.stdout and
          re.search(r"> 3\.1b Leg 1 should RETRACT.*\(signal 2: stopping\)", run.stdout) is not None,
          "Ctrl-C at a question stops it (130)", run.stdout[-800:])
    outputs_off(run.calls(), "Ctrl-C at a question")

    # Ctrl-C during a pulse.
    run = check_run(args, tmp, "sigint_pulse", imu)
    run.send("off\non\n\n")
    m = run.read_until(r"output: PWM A0 compare", 120)
    check(m is not None, "the first pulse starts")
    rc = run.interrupt()
    m = re.search(r"output: off after (\d+) ms", run.stdout)
    check(rc == 130 and m is not None and int(m[1]) < 300, "Ctrl-C during a pulse ends it early, outputs off (130)",
          run.stdout[-800:])
    outputs_off(run.calls(), "Ctrl-C during a pulse")

    # A failing FPGA write during a pulse (leg 2's compare register).
    run = check_run(args, tmp, "io_fault", imu, env={"FAKE_NIFPGA_FAIL_WRITE": str(PWM_CMP[1])})
    run.send("off\non\n" + "\ny\n" * 12)
    rc = run.finish(timeout=120)
    check(rc == 1 and re.search(r"FAULT: an FPGA register access failed \(status -52018\)", run.stdout) is not None,
          "an FPGA write that fails during a pulse stops the check (1)", run.stdout[-800:])
    check("3.3a" not in run.stdout, "before the next test")
    outputs_off(run.calls(), "an FPGA fault")

    # A pot that cannot be read (its AI register fails) while the pots are read.
    run = check_run(args, tmp, "read_fault", imu, env={"FAKE_NIFPGA_FAIL_READ": str(AI[1])})
    run.send("off\n")
    rc = run.finish()
    check(rc == 1 and "FAULT: an FPGA register access failed (status -52018)" in run.stdout and "2. Switch" not in run.stdout,
          "an FPGA read that fails while the pots are read stops the check (1) before the motor supply", run.stdout[-600:])
    outputs_off(run.calls(), "a read fault")

    # End of input at a question.
    run = check_run(args, tmp, "eof", imu)
    run.send("off\n")
    run.p.stdin.close()
    rc = run.finish()
    check(rc == 130 and "end of input: stopping" in run.stdout, "the end of input stops it (130)", run.stdout[-500:])
    outputs_off(run.calls(), "end of input")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--binary", required=True)
    ap.add_argument("--runtime", required=True)
    ap.add_argument("--fakes", required=True)
    ap.add_argument("--stewartctl", required=True)
    args = ap.parse_args()
    imu = FakeImu()
    with tempfile.TemporaryDirectory() as tmp:
        try:
            test_start_and_stop(args, tmp, imu)
            test_optional_symbols(args, tmp, imu)
            test_refusals(args, tmp, imu)
            test_check(args, tmp, imu)
            test_check_findings(args, tmp, imu)
            test_check_stops(args, tmp, imu)
        finally:
            imu.close()
    print(f"{failures} failed" if failures else "all passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
