#!/usr/bin/python3
"""Sends a vehicle record over UDP as motion-simulator software does: one datagram a sample,
its values as text separated by commas, at the record's own rate, for `stewartctl motion live`
to take (docs/motion.md, "Live over UDP").

    tools/cue_sender.py RECORD.csv --to [HOST:]PORT [--fields fx,fy,fz,wx,wy,wz] [--delay S]
                        [--garbage N] [--pause-at S --pause S] [--seconds S]

RECORD.csv is the form `stewartctl motion washout` reads (tools/synthetic_drive.py writes one).
--fields names the columns sent, in order: the same list `motion live --fields` takes (a
leading '-' sends the value negated, '_' a 0). --garbage N mixes N malformed datagrams into
the stream, evenly spread (text that is no number, too few fields, a NaN); --pause-at and
--pause stop sending for a while, as a game that is paused does; --seconds sends the
record over and over for that long. Prints one JSON line at the
end: the datagrams sent and how many were garbage.
"""
import argparse
import csv
import json
import socket
import sys
import time

GARBAGE = [b"hello", b"1.0,2.0", b"nan,0,9.81,0,0,0", b"\xff\xfe\x00", b"1,2,3,4,5,6,7,8"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("record")
    ap.add_argument("--to", required=True)
    ap.add_argument("--fields", default="fx,fy,fz,wx,wy,wz")
    ap.add_argument("--delay", type=float, default=0.0, help="seconds to wait before the first datagram")
    ap.add_argument("--garbage", type=int, default=0)
    ap.add_argument("--pause-at", type=float, default=-1.0)
    ap.add_argument("--pause", type=float, default=0.0)
    ap.add_argument("--seconds", type=float, default=0.0, help="send this long, the record over and over (0: once)")
    a = ap.parse_args()
    host, _, port = a.to.rpartition(":")
    target = (host or "127.0.0.1", int(port))
    with open(a.record, newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].lstrip().startswith("#")]
    head = [h.strip() for h in rows[0]]
    data = [[float(v) for v in r] for r in rows[1:]]
    if len(data) < 2 or "t" not in head:
        sys.exit(f"cue_sender: {a.record}: not a vehicle record")
    t_col = head.index("t")
    dt = data[1][t_col] - data[0][t_col]
    fields = []
    for name in a.fields.split(","):
        sign = -1.0 if name.startswith("-") else 1.0
        name = name.lstrip("-")
        if name != "_" and name not in head:
            sys.exit(f"cue_sender: {a.record} has no column {name}")
        fields.append((None if name == "_" else head.index(name), sign))
    total = int(round(a.seconds / dt)) if a.seconds > 0 else len(data)
    every = total // a.garbage if a.garbage > 0 else 0
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    time.sleep(a.delay)
    start = time.monotonic()
    sent = garbage = 0
    for k in range(total):
        row = data[k % len(data)]
        t = k * dt
        if a.pause_at >= 0 and t >= a.pause_at:
            t += a.pause
        wait = start + t - time.monotonic()
        if wait > 0:
            time.sleep(wait)
        values = [0.0 if c is None else s * row[c] for c, s in fields]
        sock.sendto(",".join(f"{v:.6g}" for v in values).encode(), target)
        sent += 1
        if every and k % every == every // 2:
            sock.sendto(GARBAGE[garbage % len(GARBAGE)], target)
            garbage += 1
    print(json.dumps({"sent": sent, "garbage": garbage, "dt_s": dt}))


if __name__ == "__main__":
    main()
