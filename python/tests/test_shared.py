"""Many programs on one platform: `stewartctl serve` owns the twin's link and shares it
(--share) with four clients at once: two Python programs, `stewartctl --shared watch` and a
client written here from the protocol's description that stops reading. Every reading client
gets every telemetry frame, the stalled one delays no one and counts what it lost, control
passes only when asked, anyone may disarm, the one in control that falls silent while the
platform moves is disarmed, and malformed bytes are refused in words. Run by `make test`
(ctest: python_client)."""
import json
import os
import select
import signal
import socket
import subprocess
import time

import numpy as np
import pytest

import stewart
from waiting import wait_mode

LINK_VERSION = stewart._stewart.LINK_VERSION
HEARTBEAT, ARM, TAKE_CONTROL, ACK, NACK, TELEMETRY = 0x15, 0x01, 0x30, 0x80, 0x81, 0x90
NACK_BAD_LENGTH = 1
HOME = [0.0, 0.0, 0.32, 0.0, 0.0, 0.0]


def stewartctl():
    sim = os.environ.get("STEWART_SIM", "")
    path = os.environ.get("STEWART_CTL") or os.path.join(os.path.dirname(sim), "stewartctl")
    assert os.access(path, os.X_OK), f"no stewartctl at {path} (STEWART_CTL names it)"
    return path


# -- the link's framing, written from docs/protocol.md: COBS(payload || CRC-16) || 0 -------
def crc16(data):
    crc = 0xFFFF
    for b in data:
        crc ^= b << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) if crc & 0x8000 else crc << 1
            crc &= 0xFFFF
    return crc


def frame(payload):
    data = bytes(payload) + bytes([crc16(payload) >> 8, crc16(payload) & 0xFF])
    out, block = bytearray(), bytearray()
    for b in data:
        if b == 0:
            out += bytes([len(block) + 1]) + block
            block = bytearray()
        else:
            block.append(b)
            if len(block) == 254:
                out += bytes([255]) + block
                block = bytearray()
    out += bytes([len(block) + 1]) + block
    return bytes(out) + b"\0"


def unframe(datagram):
    """The payloads of good frames in a datagram."""
    payloads = []
    for chunk in datagram.split(b"\0"):
        if not chunk:
            continue
        data, i = bytearray(), 0
        while i < len(chunk):
            code = chunk[i]
            data += chunk[i + 1:i + code]
            i += code
            if code < 255 and i < len(chunk):
                data.append(0)
        if len(data) >= 2 and crc16(data[:-2]) == (data[-2] << 8 | data[-1]):
            payloads.append(bytes(data[:-2]))
    return payloads


def command(kind, seq, body=b""):
    return bytes([kind, LINK_VERSION, seq & 0xFF, seq >> 8]) + body


class RawClient:
    """A client of the shared session in a few lines: its own socket, heartbeats when told."""

    def __init__(self, address, rcvbuf=None):
        host, port = address.rsplit(":", 1)
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        if rcvbuf:
            self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, rcvbuf)
        self.sock.connect((host, int(port)))
        self.seq = 0

    def send(self, kind, body=b""):
        self.seq += 1
        self.sock.send(frame(command(kind, self.seq, body)))
        return self.seq

    def send_raw(self, data):
        self.sock.send(data)

    def drain(self, timeout_s=0.0):
        """Every payload waiting (and arriving within timeout_s)."""
        out = []
        end = time.monotonic() + timeout_s
        while True:
            left = max(0.0, end - time.monotonic())
            if not select.select([self.sock], [], [], left)[0]:
                return out
            out += unframe(self.sock.recv(4096))

    def answer_to(self, seq, timeout_s=2.0):
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            for p in self.drain(0.05):
                if p[0] in (ACK, NACK) and int.from_bytes(p[5:7], "little") == seq:
                    return p
        raise AssertionError(f"no answer to command {seq}")


@pytest.fixture(scope="module")
def serve(tmp_path_factory):
    recordings = tmp_path_factory.mktemp("recordings")
    proc = subprocess.Popen([stewartctl(), "--twin", "--twin-args", "--seed 3 --pot-error off", "--json", "serve",
                             "--listen", "127.0.0.1:0", "--share", "127.0.0.1:0", "--recordings", str(recordings)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    line = proc.stdout.readline()
    assert line, f"serve did not start: {proc.stderr.read()[-500:]}"
    address = json.loads(line)["shared"]
    yield address
    proc.send_signal(signal.SIGINT)
    proc.communicate(timeout=20)


def test_four_clients_every_frame_and_a_stalled_one_delays_no_one(serve, tmp_path):
    a = stewart.connect(shared=serve, timeout_s=5.0)
    b = stewart.connect(shared=serve, timeout_s=5.0)
    wait_mode(a, "idle")
    # Its lines go to a file: a pipe nobody reads would stall it (that is the stalled client's
    # part below, not this one's).
    watch_out = tmp_path / "watch.jsonl"
    with open(watch_out, "w") as sink:
        watch = subprocess.Popen([stewartctl(), "--shared", serve, "--json", "watch"], stdout=sink,
                                 stderr=subprocess.PIPE, text=True)
    end = time.monotonic() + 10.0
    while time.monotonic() < end and not watch_out.read_text().startswith("{"):
        time.sleep(0.05)  # until it has joined
    # The stalled client: a heartbeat now and then, as a program whose reading thread hangs,
    # and a socket that holds a few frames.
    stalled = RawClient(serve, rcvbuf=4096)
    stalled.send(HEARTBEAT)
    t0 = a.status()["time_ms"]
    window_s = 5.0
    end = time.monotonic() + window_s
    while time.monotonic() < end:
        stalled.send(HEARTBEAT)
        time.sleep(0.1)
    t1 = a.status()["time_ms"]
    time.sleep(0.3)
    watch.send_signal(signal.SIGINT)
    err = watch.communicate(timeout=10)[1]
    lines = [json.loads(l) for l in watch_out.read_text().splitlines() if l.startswith("{")]
    assert lines, f"watch printed nothing: {err[-300:]}"
    expected = (t1 - t0) // 10  # a frame every slow step (10 ms)
    assert expected > 300
    for p in (a, b):
        f = p.frames(0)
        t_ms = np.rint(f["t"] * 1000).astype(int)
        inside = t_ms[(t_ms >= t0) & (t_ms <= t1)]
        # Every frame of the window, one per slow step, nothing lost.
        assert len(inside) == expected + 1, (len(inside), expected)
        assert np.all(np.diff(inside) == 10)
        assert f["lost"] == 0
    health = lines[-1]["link"]
    assert health["telemetry_lost"] == 0 and health["telemetry"] - lines[0]["link"]["telemetry"] >= expected, health
    # The stalled socket holds what its buffer could; its numbers say how many it lost.
    payloads = [p for p in stalled.drain(0.2) if p[0] == TELEMETRY]
    assert 0 < len(payloads) < expected / 4, len(payloads)
    seqs = [int.from_bytes(p[2:4], "little") for p in payloads]
    lost = sum((s2 - s1 - 1) % 65536 for s1, s2 in zip(seqs, seqs[1:]))
    assert lost > expected / 2, (lost, seqs[:5])
    a.close()
    b.close()


def test_control_passes_only_when_asked_and_anyone_disarms(serve):
    a = stewart.connect(shared=serve, timeout_s=5.0)
    b = stewart.connect(shared=serve, timeout_s=5.0)
    wait_mode(a, "idle")
    # Watching needs no control: parameter reads from anyone.
    assert b.get_param("kp_duty_per_m") == 250.0
    # A's first command that needs control takes it, no one having it.
    a.arm()
    wait_mode(a, "run")
    before = b.status()["reference"][:6]
    for refused in (lambda: b.hold(), lambda: b.goto([0.0, 0.0, 0.33, 0.0, 0.0, 0.0], 1.0),
                    lambda: b.set_param("kp_duty_per_m", 200.0), lambda: b.take_control()):
        with pytest.raises(stewart.NackError) as e:
            refused()
        assert e.value.reason == "not_in_control"
    time.sleep(0.1)
    assert b.status()["mode"] == "run" and b.status()["reference"][:6] == before
    assert b.get_param("kp_duty_per_m") == 250.0
    # Disarm from a program not in control is taken.
    b.disarm()
    wait_mode(a, "idle")
    # Asked for, control passes; then the other is refused.
    b.take_control(take_over=True)
    with pytest.raises(stewart.NackError) as e:
        a.arm()
    assert e.value.reason == "not_in_control"
    assert a.status()["mode"] == "idle"
    b.release_control()
    with pytest.raises(stewart.NackError):
        b.release_control()  # it no longer has it
    a.take_control()
    a.release_control()
    a.close()
    b.close()


def test_the_one_in_control_falling_silent_while_moving_is_disarmed(serve):
    watcher = stewart.connect(shared=serve, timeout_s=5.0)
    a = stewart.connect(shared=serve, timeout_s=5.0)
    wait_mode(a, "idle")
    a.arm()
    wait_mode(watcher, "run")
    a.close()  # its heartbeat stops, as a program that crashed
    t_closed = time.monotonic()
    wait_mode(watcher, "idle", timeout_s=5.0)
    # One second of silence (SharedLink::kControllerSilenceMs), then the disarm.
    assert 0.8 < time.monotonic() - t_closed < 3.0
    # No one is in control now: another program's first command takes it.
    watcher.take_control()
    watcher.release_control()
    watcher.close()


def test_malformed_bytes_are_refused_and_change_nothing(serve):
    watcher = stewart.connect(shared=serve, timeout_s=5.0)
    wait_mode(watcher, "idle")
    raw = RawClient(serve)
    raw.send(HEARTBEAT)
    # A command of the wrong length: nacked bad_length with its number.
    raw.seq += 1
    raw.send_raw(frame(command(ARM, raw.seq, b"\x01\x02")))
    r = raw.answer_to(raw.seq)
    assert r[0] == NACK and r[7] == NACK_BAD_LENGTH
    # A take_control whose flag is neither 0 nor 1.
    r = raw.answer_to(raw.send(TAKE_CONTROL, b"\x07"))
    assert r[0] == NACK
    # Bytes that are no frame (a broken CRC, noise): nothing is answered, nothing moves.
    raw.send_raw(b"\x05\x01\x02\x03\x04\x00" + bytes(range(1, 200)) + b"\0")
    r = raw.answer_to(raw.send(HEARTBEAT))
    assert r[0] == ACK
    time.sleep(0.2)
    assert watcher.status()["mode"] == "idle"
    # A provisioning never goes through a shared session.
    r = raw.answer_to(raw.send(0x20, bytes(1 + 32 + 8)))
    assert r[0] == NACK
    watcher.close()
