#!/usr/bin/env python3
"""The machine's phase: a fixed CPU-bound Python loop, timed. This project's virtual machines run
the same code 2-3x faster in some hours than in others (docs/performance.md); the probe says which
kind of hour a measurement was made in. Compare its figures only with figures of this script.
    python3 docs/phase_probe.py"""
import time

t = time.time()
s = 0
for i in range(3_000_000):
    s += i * i % 7
print(f"probe {time.time() - t:.2f} s")
