"""N calls of one Python call form of ``Controller.step``, for callgrind instruction counts
(docs/benchmarks.md, "Instruction counts"):

    PYTHONHASHSEED=0 valgrind --tool=callgrind --callgrind-out-file=/dev/null \
        python benches/python_instructions.py FORM N

FORM is numpy, lists, step_into or batch; run two N and divide the difference of the counts by
the difference of N (for batch, add ``--toggle-collect='*step_batch*'``).
"""

import sys

import numpy as np

from mecanum_adrc import Controller

form, n = sys.argv[1], int(sys.argv[2])
c = Controller()
c.reset([0.0, 0.0, 0.0])
rng = np.random.default_rng(0)
ys = [rng.normal(0, 1e-6, 3) for _ in range(256)]
ylists = [y.tolist() for y in ys]
p, v, a = np.array([-0.2, 0.2, 0.0]), np.zeros(3), np.zeros(3)
out = np.empty(3)
if form == "numpy":
    for k in range(n):
        c.step(ys[k & 255], p, v, a)
elif form == "lists":
    pl, vl, al = p.tolist(), v.tolist(), a.tolist()
    for k in range(n):
        c.step(ylists[k & 255], pl, vl, al)
elif form == "step_into":
    for k in range(n):
        c.step_into(out, ys[k & 255], p)
elif form == "batch":
    Y = np.tile(np.stack(ys), (max(n // 256, 1), 1))[:n]
    P = np.tile(p, (len(Y), 1))
    if n:
        c.step_batch(Y, P)
