#!/usr/bin/env python3
"""Reads Phantom's two-fluid DUSTYWAVE dump, checks it against multigrain's exact solution and
plots the gas velocity of every particle beside it (dustywave.png).

    PYTHONPATH=build/python /usr/bin/python3 python/examples/check_phantom_dump.py \
        verification/fixtures/phantom/dustywave_K1000_00001
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import multigrain

dump = sys.argv[1]
snap = multigrain.read_snapshot(dump)
result = multigrain.check("dustywave", dump, K=1000)
err = result["errors"]["v_g"]
print(f"{dump}: t = {snap['t']:.3g}, {snap['m'].size} gas particles; "
      f"L1(v_g) = {err['L1']:.3g} over {err['points']} particles")

# Our frame: check shifts Phantom's x by the offset it reports (its wave starts at xmin).
shift = result["frame"]["x_shift"]
x = np.mod(snap["x0"] + shift, 1.0)
xs = np.linspace(0, 1, 400)
exact = multigrain.analytic.dustywave(x=xs, t=snap["t"], K=1000)
fig, ax = plt.subplots(figsize=(6, 3.5))
ax.plot(x, snap["v0"], ".", ms=2, label="Phantom, gas particles")
ax.plot(xs, exact["v_g"], "k-", lw=1, label="exact (multigrain)")
ax.set_xlabel("x")
ax.set_ylabel("v_g")
ax.legend(frameon=False)
fig.tight_layout()
fig.savefig("dustywave.png", dpi=120)
print("wrote dustywave.png")
