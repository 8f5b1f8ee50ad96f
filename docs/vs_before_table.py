#!/usr/bin/env python3
"""Tables of docs/vs_before.sh's output: per size, each scene's mean paths/s before → after
(the ratio), the geometric mean of the ratios, and on how many scenes the 4x holds."""
import collections, math, sys

rows = [l.rstrip('\n').split('\t') for l in open(sys.argv[1])][1:]
try:  # the host and adapter vs_before.sh recorded beside the table (since session 33)
    print(open(sys.argv[1] + '.host').read().rstrip())
except OSError:
    pass
vals = collections.defaultdict(list)  # (size, scene, integrator, binary) -> paths/s
for r, size, scene, binary, integ, v in rows:
    vals[(int(size), scene, integ, binary)].append(float(v))

def fmt(v):
    return f'{v / 1e6:.2f} M' if v >= 1e6 else f'{v / 1e3:.0f} k'

integs = ['pt', 'lt', 'bdpt']
summary = []
for size in sorted({k[0] for k in vals}):
    scenes = sorted({k[1] for k in vals if k[0] == size})
    print(f'\n{size}²:\n')
    print('| scene | PT | LT | BDPT |\n| --- | --- | --- | --- |')
    logs = {i: [] for i in integs}
    for sc in scenes:
        cells = []
        for i in integs:
            b, a = vals.get((size, sc, i, 'before')), vals.get((size, sc, i, 'after'))
            if not b or not a:
                cells.append('–'); continue
            mb, ma = sum(b) / len(b), sum(a) / len(a)
            logs[i].append(math.log(ma / mb))
            cells.append(f'{fmt(mb)} → {fmt(ma)} ({ma / mb:.2f}×)')
        print(f'| {sc} | ' + ' | '.join(cells) + ' |')
    gm = [math.exp(sum(logs[i]) / len(logs[i])) if logs[i] else float('nan') for i in integs]
    print('| geometric mean | ' + ' | '.join(f'{g:.2f}×' for g in gm) + ' |')
    held = [sum(1 for x in logs[i] if x >= math.log(4.0)) for i in integs]
    summary.append((size, held, gm, len(scenes)))
print('\n| size | the 4× on (PT, LT, BDPT) | geometric means |\n| --- | --- | --- |')
for size, held, gm, n in summary:
    print(f'| {size}² | {", ".join(map(str, held))} of {n} | ' + ', '.join(f'{g:.2f}×' for g in gm) + ' |')
