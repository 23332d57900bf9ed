#!/usr/bin/env python3
"""The link's figures on this machine (make bench-link): stewartctl against the real-time
twin on loopback.

- command round trip: `stewartctl ping --count 500` (heartbeat to its ack), p50/p99/max;
- telemetry to three Foxglove clients at once (Foxglove's own client package), from the
  moment stewartctl read the frame to the moment each client has it, p50/p99, while the
  same stewartctl records the session to MCAP;
- stewartctl's memory (RSS) over the run, which must stay flat.

  tools/link_bench.py BIN_DIR [SECONDS]   (default 60; an hour: 3600)
"""
import json
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time

BIN = sys.argv[1]
SECONDS = int(sys.argv[2]) if len(sys.argv) > 2 else 60
NODE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "node")


def free_port(kind):
    s = socket.socket(socket.AF_INET, kind)
    s.bind(("127.0.0.1", 0))
    p = s.getsockname()[1]
    s.close()
    return p


def rss_kb(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return -1


tmp = tempfile.mkdtemp(prefix="link_bench_")
key = f"{tmp}/key"
fd = os.open(key, os.O_WRONLY | os.O_CREAT, 0o600)
os.write(fd, (os.urandom(32).hex() + "\n").encode())
os.close(fd)
udp = free_port(socket.SOCK_DGRAM)
twin = subprocess.Popen([f"{BIN}/stewart_sim", "--realtime", "--link", f"udp:127.0.0.1:{udp}", "--key", key,
                         "--pot-error", "off"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
ctl = [f"{BIN}/stewartctl", "--udp", f"127.0.0.1:{udp}", "--key", key, "--json"]
try:
    time.sleep(1.0)
    ping = subprocess.run(ctl + ["ping", "--count", "500"], capture_output=True, text=True, timeout=120)
    rtt = json.loads(ping.stdout.splitlines()[-1])["rtt_ms"]
    print(f"command round trip (500 heartbeats): p50 {rtt['p50']:.3f} ms, p99 {rtt['p99']:.3f} ms, max {rtt['max']:.3f} ms")

    ws = free_port(socket.SOCK_STREAM)
    server = subprocess.Popen(ctl + ["--foxglove", str(ws), "record", f"{tmp}/bench.mcap", "--duration", str(SECONDS + 3)],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(1.5)
    clients = [subprocess.Popen(["node", f"{NODE}/foxglove_check.mjs", f"ws://127.0.0.1:{ws}", str(SECONDS), "normal"],
                                stdout=subprocess.PIPE, text=True) for _ in range(3)]
    samples = []
    start = time.time()
    while time.time() - start < SECONDS:
        samples.append((time.time() - start, rss_kb(server.pid)))
        time.sleep(min(10, max(1, SECONDS / 12)))
    results = [json.loads(c.communicate(timeout=60)[0]) for c in clients]
    samples.append((time.time() - start, rss_kb(server.pid)))
    server.wait(timeout=60)
    for k, r in enumerate(results):
        lat = r["latency_ms"]
        print(f"Foxglove client {k + 1} of 3: {r['counts']['/telemetry']} telemetry frames in {SECONDS} s; "
              f"latency p50 {lat['p50']:.3f} ms, p99 {lat['p99']:.3f} ms")
    print("stewartctl RSS: " + ", ".join(f"{kb / 1024:.1f} MiB at {t:.0f} s" for t, kb in samples[:: max(1, len(samples) // 6)]) +
          f"; last {samples[-1][1] / 1024:.1f} MiB")
    print(f"recording: {os.path.getsize(f'{tmp}/bench.mcap') / 1e6:.1f} MB for {SECONDS + 3} s")
finally:
    twin.send_signal(signal.SIGINT)
    twin.wait(10)
