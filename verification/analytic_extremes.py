#!/usr/bin/env python3
"""Every analytic problem at its parameter extremes (t -> inf, K -> 0 and inf, eps -> 0 and 1,
sizes -> 0 and inf), each against its limit, worked out by hand and written beside the row: a
conserved momentum, a stationary state, free streaming, the dust-free gas, the perfectly coupled
mixture. A limit the solution cannot reach in double precision is refused, with its range, by
bad_inputs.sh. Prints the table; exits 1 if any row is off its limit.
Usage: analytic_extremes.py path/to/multigrain"""
import csv
import io
import math
import subprocess
import sys

mg = sys.argv[1]
k = 2 * math.pi
ct = 1 / math.sqrt(2)  # the mixture's sound speed, rho_g = rho_d = 1
# tau0 Omega^2 t of the 0.1 um grains at the midplane over 15 orbits, the column's defaults
# (R = 50 au, H/R = 0.05, 1 Msun, rho_g0 = 6e-13, grain density 3 g/cm^3; Epstein with
# v_th = sqrt(8/pi) cs).
omega = math.sqrt(1.3271244e26 / (50 * 1.495978707e13) ** 3)
cs = 0.05 * 50 * 1.495978707e13 * omega
tau0 = 3.0 * 1e-5 / (6e-13 * math.sqrt(8 / math.pi) * cs)
midplane_fall = tau0 * omega ** 2 * 15 * 2 * math.pi / omega
# (problem and options, column, row, limit, tolerance, why)
rows = [
    ("dustybox --t 1e300", "v_g", 0, 0.5, 1e-15, "t -> inf: the barycentric velocity"),
    ("dustybox --t 1e300", "v_d", 0, 0.5, 1e-15, "t -> inf: the barycentric velocity"),
    ("dustybox --K 1e300 --t 0.1", "v_d", 0, 0.5, 1e-15, "K -> inf: coupled at once"),
    ("dustybox --K 1e-300 --t 1", "v_d", 0, 1.0, 1e-15, "K -> 0: the dust keeps its velocity"),
    ("dustybox --K 1e-300 --t 1", "v_g", 0, 0.0, 1e-15, "K -> 0: the gas stays at rest"),
    ("dustybox --rhod 1e-6 --K 1 --t 100", "v_d", 0, 1e-6 / (1 + 1e-6), 1e-18,
     "eps -> 0: the trace dust ends at the barycentric velocity"),
    ("dustybox --rhod 1e6 --t 100", "v_g", 0, 1e6 / (1 + 1e6), 1e-12,
     "eps -> 1: the gas ends at the dust's velocity"),
    ("dustywave --t 1e300 --x 0", "rho_d", 0, 1 - k * 1e-4 / 1000, 5e-16,
     "t -> inf: the stationary dust density -k rho_d^2 A cs/K"),
    ("dustywave --t 1e300 --x 0", "v_g", 0, 0.0, 1e-20, "t -> inf: at rest"),
    ("dustywave --K 0 --t 10 --x 0", "rho_d", 0, 1 - 1e-4 * k * 10, 1e-14,
     "K -> 0: free streaming, rho_d0 (1 - A k cs t) at x = 0"),
    ("dustywave --K 0 --t 0.37 --x 0.05", "rho_g", 0, 1 + 1e-4 * math.sin(k * (0.05 - 0.37)),
     1e-15, "K -> 0: the gas's own sound wave at cs"),
    (f"dustywave --K 1e8 --vfac {ct!r} --t 0.6 --x 0.1", "rho_g", 0,
     1 + 1e-4 * math.sin(k * (0.1 - ct * 0.6)), 1e-11,
     "K -> inf (1e8): the mixture's wave at cs sqrt(rho_g/rho)"),
    ("dustywave --rhod 1e-6 --K 1e-2 --t 0.37 --x 0.05", "rho_g", 0,
     1 + 1e-4 * math.sin(k * (0.05 - 0.37)), 2e-10,
     "eps -> 0: the gas's sound wave, to the backreaction O(rho_d/rho_g) A = 1e-10"),
    ("dustywave --rhod 1e-12 --t 0.37 --x 0.05", "rho_g", 0, "soundwave --t 0.37 --x 0.05", 1e-15,
     "eps -> 0 with a drag rate of 1e15 (a trace, solved apart): the dust-free sound wave"),
    ("dustywave --rhod 1e-12 --t 0.37 --x 0.05", "v_d", 0, None, 1e-15,
     "eps -> 0, stiff: the trace moves with the gas"),
    ("soundwave --t 1e9 --x 0.25", "rho_g", 0, 1 + 1e-4, 1e-12,
     "t = 1e9 periods, the largest the phase allows: back at the start"),
    ("diffusion --t 1e300 --x 0", "eps", 0, 0.0, 1e-100, "t -> inf: spread to nothing"),
    ("diffusion --eps 1e-300 --t 1 --x 0", "eps", 0, 1e-300, 1e-306,
     "eps -> 0: no diffusion (D ~ eps)"),
    ("dustyshock --dtg 0 --gamma 1.4 --t 0.2 --x 0.1", "rho_g", 0, "sod --t 0.2 --x 0.1", 1e-15,
     "eps -> 0: Sod's gas"),
    ("dustyshock --t 1e300 --x 0.5", "rho_g", 0, "dustyshock --t 1 --x 5e-301", 1e-15,
     "t -> inf: the state at x/t = 0 (self-similar)"),
    ("sod --t 1e300 --x 0.5", "v_g", 0, "sod --t 1 --x 5e-301", 1e-15,
     "t -> inf: the state at x/t = 0 (self-similar)"),
    ("dustyshock-drag --x 1e300", "v_d", 0, "dustyshock-drag --x 1e300", 1e-15, None),
    ("settling-front --t 1e300 --x 7.5", "z10", 0, 0.0, 0.0, "t -> inf: every grain settled"),
    ("settling-front --t 1e300 --x 7.5", "z1", 0, 0.0, 0.0, "t -> inf: every grain settled"),
    ("settling-front --sizes 1e-300 --t 1 --x 7.5", "z", 0, 7.5, 1e-12,
     "size -> 0: tau -> 0, no fall"),
    ("settling-front --sizes 1e300 --t 1 --x 7.5", "z", 0, 0.0, 0.0,
     "size -> inf: at the midplane at once (TVA)"),
    ("settling-front --t 15 --x 1e-300", "z1", 0, 1e-300 * math.exp(-midplane_fall), 1e-313,
     "z0 -> 0: tau = tau0 there, z0 exp(-tau0 Omega^2 t)"),
    ("settling --t 1e6 --x 1", "eps1", 0, 0.0, 1e-15, "t -> inf: no dust left at 0.4 H"),
]


def value(args, column, row):
    out = subprocess.run([mg, "analytic"] + args.split(), capture_output=True, text=True)
    if out.returncode != 0:
        raise RuntimeError(f"exit {out.returncode}: {out.stderr.strip()}")
    return float(list(csv.DictReader(io.StringIO(out.stdout)))[row][column])


# The dusty shock's drag relaxes over a finite length: far downstream, the jump's final state
# (the same for gas and dust), read from the gas there: so that row compares v_d with v_g.
rows = [r if r[5] else (r[0], "v_d", 0, None, 1e-9, "x -> inf: gas and dust at the post-shock "
                                                   "velocity") for r in rows]
# A limit of None is the row's own gas velocity (gas and dust moving together).
failures = 0
print(f"{'problem and options':58} {'column':7} {'value':>24} {'limit':>24} {'|diff|':>9}  why")
for args, column, row, limit, tol, why in rows:
    try:
        got = value(args, column, row)
        if limit is None:
            limit = value(args, "v_g", row)
        elif isinstance(limit, str):
            limit = value(limit, column, row)
        diff = abs(got - limit)
        ok = math.isfinite(got) and diff <= tol
        print(f"{args:58} {column:7} {got!r:>24} {limit!r:>24} {diff:9.1e}  {why}"
              f"{'' if ok else '  <-- FAIL (tolerance %g)' % tol}")
    except RuntimeError as e:
        ok = False
        print(f"{args:58} {column:7} FAIL: {e}")
    failures += not ok
print(f"analytic extremes: {len(rows)} rows, {failures} off their limit")
sys.exit(1 if failures else 0)
