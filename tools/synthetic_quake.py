#!/usr/bin/python3
"""A synthetic ground acceleration record, in the CSV form `stewartctl motion earthquake`
reads, for tests and for trying the tool without a real record.

    tools/synthetic_quake.py OUT.csv [--pga G] [--seed N] [--duration S]

Eight sines between 1 and 4 Hz with random phases under an envelope (a 2 s build-up, then
an exponential decay), scaled to the peak ground acceleration PGA (g). Then a baseline
offset of 0.003 g and a trend of 0.0002 g/s are added: a real record's usual faults, which
the tool removes. Sampled at 100 Hz. Real records (PEER, ESM, K-NET) come in this form
once their header is turned into `time,accel_g`.
"""
import argparse
import math
import random


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("--pga", type=float, default=0.3)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--duration", type=float, default=12.0)
    a = ap.parse_args()
    rng = random.Random(a.seed)
    waves = [(rng.uniform(1, 4), rng.uniform(0, 2 * math.pi)) for _ in range(8)]
    n = int(round(a.duration / 0.01))
    accel = []
    for k in range(n):
        t = k * 0.01
        env = (t / 2) ** 2 if t < 2 else math.exp(-0.35 * (t - 2))
        accel.append(env * sum(math.sin(2 * math.pi * f * t + p) for f, p in waves))
    top = max(abs(v) for v in accel)
    with open(a.out, "w") as f:
        f.write(f"# synthetic record: PGA {a.pga} g, seed {a.seed}\ntime,accel_g\n")
        for k, v in enumerate(accel):
            f.write(f"{k * 0.01:.2f},{a.pga * v / top + 0.003 + 0.0002 * k * 0.01:.6f}\n")


if __name__ == "__main__":
    main()
