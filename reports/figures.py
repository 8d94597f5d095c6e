"""The report's figures, one function per kind, each a function of one study's results:
(png bytes, the rows of numbers it draws) or (None, []) when the study has nothing to draw.
Over 400 lines: ten kinds sharing one look (sizes, residual panels, labels); a file per kind
would scatter it."""
import bisect
import csv
import io
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from results_view import *  # noqa: E402,F401,F403

HERE = os.path.dirname(os.path.abspath(__file__))


def fig_bytes(fig):
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, bbox_inches="tight")
    plt.close(fig)
    return buf.getvalue()


def convergence_figure(study):
    """Error against resolution per group and field of each order check, the expected slope
    drawn through the finest point."""
    checks = order_checks(study)
    if not checks or not study["resolution"]:
        return None, []
    fields = []
    for c in checks:
        if (c["field"], c["norm"]) not in fields:
            fields.append((c["field"], c["norm"]))
    # The expected slope only where an order is promised (the check's groups).
    expected = {(c["field"], c["norm"], c["group"]): c["expected"] for c in checks}
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    rows = []
    names = set()
    for key, runs in groups(study).items():
        for field, norm in fields:
            pts = [(r["resolution"], error(r, field, norm)) for r in runs
                   if ok(r) and error(r, field, norm)]
            if len(pts) < 2:
                continue
            pts.sort()
            # Errors drawn relative to the field's scale (the axis names it), kept raw in the CSV.
            scale, _ = error_scale(study, runs[0], field)
            name = normalised_name(study, runs[0], field, norm)
            names.add(name)
            xs, ys = zip(*pts)
            label = name + (f" [{key}]" if key else "")
            line, = ax.loglog(xs, [y / scale for y in ys], "o-", label=label)
            # Another code's errors on the same runs (a peer placed by its labels), open marks.
            theirs = [(r["resolution"], p["value"]) for p in study.get("peers", [])
                      if p["field"] == field and p["norm"] == norm and p.get("where")
                      for r in runs if ok(r) and matches(r, p["where"])]
            if theirs:
                theirs.sort()
                tx, ty = zip(*theirs)
                code = study["peers"][0]["code"]
                ax.loglog(tx, [y / scale for y in ty], "s--", mfc="none", color=line.get_color(),
                          alpha=0.7, label=f"{label} ({code})")
                rows += [{"group": key, "field": field, "norm": norm, "resolution": x,
                          "error": y, "scale": scale, "code": code} for x, y in theirs]
            p = expected.get((field, norm, key))
            if p is not None:
                ax.loglog(xs, [ys[-1] / scale * (x / xs[-1]) ** (-p) for x in xs], ":",
                          color="grey")
            rows += [{"group": key, "field": field, "norm": norm, "resolution": x, "error": y,
                      "scale": scale} for x, y in pts]
    if not rows:
        plt.close(fig)
        return None, []
    ax.set_xlabel(resolution_label(study))
    ax.set_ylabel(next(iter(names)) if len(names) == 1 else
                  "error relative to its scale (the legend's norm/scale)")
    ax.set_title(f"{study['name']}: convergence (dotted: expected slope)", fontsize=9)
    ax.legend(fontsize=7)
    ax.grid(True, which="both", alpha=0.3)
    return fig_bytes(fig), rows


def groups_with_own_exact(panels, field):
    """The groups whose exact solution of `field` is not one an earlier group already has:
    each gets its own curve (a shared one is drawn once)."""
    def same(a, b):
        # b's exact interpolated at a's coordinates: one solution if nearly all points agree
        # (particles of two runs sit a little apart, and a jump moves between them).
        xs, ys = zip(*b)
        scale = max(1e-300, max(abs(v) for _, v in a + b))
        agree = 0
        for x, y in a:
            k = min(max(bisect.bisect_left(xs, x), 1), len(xs) - 1)
            x0, x1, y0, y1 = xs[k - 1], xs[k], ys[k - 1], ys[k]
            yb = y0 if x1 == x0 else y0 + (y1 - y0) * (x - x0) / (x1 - x0)
            agree += abs(yb - y) <= 1e-6 * scale
        return agree >= 0.98 * len(a)

    seen, out = [], []
    for key, _, prof in panels:
        f = prof["fields"].get(field)
        if not f or not f["coordinate"]:
            continue
        exact = sorted(zip(f["coordinate"], f["exact"]))
        if not any(len(exact) > 1 and len(e) > 1 and same(exact, e) for e in seen):
            seen.append(exact)
            out.append(key)
    return out


def profile_figure(study):
    """The finest run of each group: particles against that group's exact solution, per field,
    with the residual (simulated - exact) under each."""
    fields = study["profile_fields"]
    if not fields:
        return None, []
    panels = []
    where = study.get("profile_where") or {}
    for key, runs in groups(study).items():
        runs = [r for r in runs if matches(r, where)]
        if not runs:
            continue
        run = finest(study, runs)
        prof = run["summary"].get("profiles") if ok(run) else None
        if not prof:
            continue
        panels.append((key, run, prof))
    if not panels:
        return None, []
    # The cells drawn: each field with every group overlaid, or, for the paper's Figs. 4 and 5
    # (a velocity-reconstruction axis), each group in a panel of its own, as the paper draws
    # off, linear and mc side by side.
    by_group = any(a["name"] == "reconstruct" for a in study["axes"]) and len(panels) > 1
    differences = len(panels) == 2 and any(c["kind"] == "same_fields" for c in study["checks"])
    cells = [(field, [p]) for field in fields for p in panels] if by_group else \
        [(field, panels) for field in fields]
    per_row = len(panels) if by_group else min(len(fields), 5)
    rows_of_fields = (len(cells) + per_row - 1) // per_row
    fig, grid = plt.subplots(2 * rows_of_fields, per_row, figsize=(4.2 * per_row,
                                                                   4.8 * rows_of_fields),
                             squeeze=False, sharex="col",
                             gridspec_kw={"height_ratios": [3, 1.3] * rows_of_fields})
    for k in range(len(cells), rows_of_fields * per_row):  # unused panels
        grid[2 * (k // per_row)][k % per_row].set_visible(False)
        grid[2 * (k // per_row) + 1][k % per_row].set_visible(False)
    length, time_text = axis_units(study)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    rows = []
    for i, (field, shown) in enumerate(cells):
        ax, res = grid[2 * (i // per_row)][i % per_row], grid[2 * (i // per_row) + 1][i % per_row]
        own_exact = groups_with_own_exact(shown, field)
        first = None
        for key, run, prof in shown:
            g = [p[0] for p in panels].index(key)
            f = prof["fields"].get(field)
            if not f:
                continue
            colour = colours[g % len(colours)]
            order = sorted(range(len(f["coordinate"])), key=lambda k: f["coordinate"][k])
            xs = [f["coordinate"][k] for k in order]
            sim = [f["simulated"][k] for k in order]
            exact = [f["exact"][k] for k in order]
            ax.plot(xs, sim, ".", ms=2.5, color=colour, label=key or "simulation")
            if key in own_exact:
                shared = len(own_exact) == 1
                ax.plot(xs, exact, "-", lw=1, color="black" if shared else colour,
                        label="exact" if shared else f"exact [{key}]")
            if differences:
                # Equal sub-species against one species (the paper's Fig. 1): the difference
                # between the runs, particle by particle (in order of the coordinate).
                if first is None:
                    first = (key, sim)
                elif len(first[1]) == len(sim):
                    res.plot(xs, [a - b for a, b in zip(sim, first[1])], ".", ms=2,
                             color=colour, label=f"{key} − {first[0]}")
                    res.legend(fontsize=6, markerscale=3)
            else:
                res.plot(xs, [a - b for a, b in zip(sim, exact)], ".", ms=2, color=colour)
            rows += [{"group": key, "field": field, "t": prof["t"], prof["coordinate"]: c,
                      "simulated": s_, "exact": e}
                     for c, s_, e in zip(f["coordinate"], f["simulated"], f["exact"])]
        coordinate = panels[0][2]["coordinate"]
        label = field_label(study, panels[0][1], field)
        res.set_xlabel(f"{coordinate} [{length}]")
        ax.set_ylabel(label)
        res.set_ylabel("difference of runs" if differences else "simulated − exact", fontsize=8)
        res.axhline(0.0, color="black", lw=0.6)
        at = "".join(f", {k} = {v}" for k, v in where.items())
        if by_group:
            at += f", {shown[0][0]}"
        ax.set_title(f"{label}, {time_text(panels[0][2]['t'])}{at}", fontsize=8)
        ax.legend(fontsize=6, markerscale=3, loc="best", framealpha=0.6)
        for a in (ax, res):
            a.grid(True, alpha=0.3)
            a.tick_params(labelsize=7)
    fig.suptitle(study["name"], fontsize=10)
    fig.tight_layout()
    return fig_bytes(fig), rows


def dust_density_figure(study):
    """The paper's Fig. 3: every species' dust density rho_d,j = eps_j rho against height, the
    reference's as lines, from the finest run's profiles of eps_j and the mixture density rho
    (the same particles, in the same order); under it each species' difference in units of its
    reference peak."""
    if study["scene"] != "settling":
        return None, []
    where = study.get("profile_where") or {}
    runs = [r for r in study["runs"] if ok(r) and matches(r, where)
            and "rho" in ((r["summary"].get("profiles") or {}).get("fields") or {})]
    if not runs:
        return None, []
    run = finest(study, runs)
    prof = run["summary"]["profiles"]
    rho = prof["fields"]["rho"]
    species = sorted((int(k[3:]) for k in prof["fields"] if k.startswith("eps") and k[3:].isdigit()))
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7.5, 6.2), sharex=True,
                                      gridspec_kw={"height_ratios": [2.2, 1]})
    cmap = plt.get_cmap("viridis")
    length, time_text = axis_units(study)
    rows, peaks = [], []
    for n, j in enumerate(species):
        eps = prof["fields"][f"eps{j}"]
        if eps["coordinate"] != rho["coordinate"]:
            continue  # not the same particles: nothing to multiply
        z = eps["coordinate"]
        sim = [e * r for e, r in zip(eps["simulated"], rho["simulated"])]
        ref = [e * r for e, r in zip(eps["exact"], rho["exact"])]
        peak = max(ref) if ref else 0.0
        if peak <= 0:
            continue
        peaks.append(peak)
        colour = cmap(n / max(1, len(species) - 1))
        label = field_label(study, run, f"rho_d{j}")
        order = sorted(range(len(z)), key=lambda k: z[k])
        top.plot([z[k] for k in order], [max(sim[k], 1e-30) for k in order], ".", ms=2,
                 color=colour, label=label)
        top.plot([z[k] for k in order], [max(ref[k], 1e-30) for k in order], "-", lw=0.8,
                 color=colour)
        bottom.plot([z[k] for k in order], [(sim[k] - ref[k]) / peak for k in order], ".",
                    ms=1.5, color=colour)
        rows += [{"species": j, "size": label, prof["coordinate"]: a, "rho_d": b,
                  "rho_d_reference": c} for a, b, c in zip(z, sim, ref)]
    if not rows:
        plt.close(fig)
        return None, []
    top.set_yscale("log")
    # Down to a thousandth of the smallest species' peak: the fronts' drop, not the reference's
    # emptied tails (1e-17 above the largest grains' fronts).
    top.set_ylim(bottom=1e-3 * min(peaks))
    top.set_ylabel("ρ_d,j = ε_j ρ  [ρ_g0]", fontsize=8)
    top.legend(fontsize=6, markerscale=3, ncol=2, loc="lower left", framealpha=0.6)
    top.set_title(f"{study['name']}: dust density of every species (lines: reference), "
                  f"{time_text(prof['t'])}", fontsize=8)
    bottom.set_ylabel("(simulated − reference) / reference peak", fontsize=7)
    bottom.set_xlabel(f"{prof['coordinate']} [{length}]", fontsize=8)
    bottom.axhline(0.0, color="black", lw=0.6)
    for a in (top, bottom):
        a.grid(True, alpha=0.3)
        a.tick_params(labelsize=7)
    fig.tight_layout()
    return fig_bytes(fig), rows


def section_figure(study):
    """The paper's Fig. 2: each species' dust density rho eps_j in a cross-section of the 3D
    column (the finest run's particles within half a spacing of the box's middle in y)."""
    runs = [r for r in study["runs"] if ok(r) and (r["summary"].get("profiles") or {}).get("section")]
    if not runs:
        return None, []
    run = finest(study, runs)
    prof = run["summary"]["profiles"]
    sec = prof["section"]
    species = len(sec["rho_d"])
    per_row = min(species, 5)
    nrows = (species + per_row - 1) // per_row
    fig, grid = plt.subplots(nrows, per_row, figsize=(2.6 * per_row, 4.4 * nrows), squeeze=False,
                             sharey=True)
    length, time_text = axis_units(study)
    rows = []
    for j in range(nrows * per_row):
        ax = grid[j // per_row][j % per_row]
        if j >= species:
            ax.set_visible(False)
            continue
        values = sec["rho_d"][j]
        floor = max(max(values) * 1e-4, 1e-300) if values else 1e-300
        logs = [math.log10(max(v, floor)) for v in values]
        im = ax.scatter(sec["x"], sec["z"], c=logs, s=6, cmap="viridis", linewidths=0)
        ax.set_title(field_label(study, run, f"eps{j + 1}").replace("ε_", "ρ_d,"), fontsize=8)
        ax.set_xlabel(f"x [{length}]", fontsize=8)
        if j % per_row == 0:
            ax.set_ylabel(f"z [{length}]", fontsize=8)
        ax.tick_params(labelsize=7)
        cb = fig.colorbar(im, ax=ax, fraction=0.08, pad=0.02)
        cb.set_label("log10 ρ_d [ρ_g0]", fontsize=7)
        cb.ax.tick_params(labelsize=6)
        rows += [{"species": j + 1, "x": x, "z": z, "rho_d": v}
                 for x, z, v in zip(sec["x"], sec["z"], values)]
    fig.suptitle(f"{study['name']}: dust density of each species, cross-section at y = "
                 f"{sec['y']:.3g} {length}, {time_text(prof['t'])} (the paper's Fig. 2)",
                 fontsize=9)
    fig.tight_layout()
    return fig_bytes(fig), rows


def fronts_figure(study):
    """Settling: each resolved front's error against grain size, as a share of its fall and in
    particle spacings against the spacings fallen (a front is read to a fraction of a spacing, so
    its relative error can be small only once it has fallen many)."""
    if study["scene"] != "settling" or is_stress(study):
        return None, []
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 3.8))
    rows = []
    for g, (key, runs) in enumerate(groups(study).items()):
        run = finest(study, runs)
        s = run["summary"] if ok(run) else {}
        if "front_rel_error" not in s:
            continue
        try:
            sizes = grain_sizes_um(s.get("params", {}))
        except (KeyError, ValueError, ZeroDivisionError):
            continue
        resolved = s.get("front_resolved", [1] * len(sizes))
        pts = [(sz, 100 * e, es, fs) for sz, e, es, fs, r in
               zip(sizes, s["front_rel_error"], s.get("front_error_spacings", []),
                   s.get("front_fallen_spacings", []), resolved) if r]
        if not pts:
            continue
        label = key or "finest run"
        left.semilogx([p[0] for p in pts], [p[1] for p in pts], "o-", ms=4, label=label)
        right.loglog([max(p[3], 1e-3) for p in pts], [max(abs(p[2]), 1e-4) for p in pts], "o",
                     ms=4, label=label)
        rows += [{"group": key, "size_um": p[0], "front_rel_error_percent": p[1],
                  "front_error_spacings": p[2], "front_fallen_spacings": p[3]} for p in pts]
    if not rows:
        plt.close(fig)
        return None, []
    left.axhline(0.0, color="black", lw=0.6)
    for y in (-1, 1):
        left.axhline(y, color="grey", lw=0.6, ls=":")
    left.set_xlabel("grain radius [µm]")
    left.set_ylabel("front error [% of its fall]")
    left.set_title("resolved fronts at the end (dotted: ±1 %)", fontsize=8)
    right.set_xlabel("reference front's fall [particle spacings]")
    right.set_ylabel("|front error| [particle spacings]")
    right.set_title("the same fronts in particle spacings", fontsize=8)
    for a in (left, right):
        a.grid(True, which="both", alpha=0.3)
        a.legend(fontsize=6)
        a.tick_params(labelsize=7)
    fig.suptitle(f"{study['name']}: settling fronts", fontsize=9)
    fig.tight_layout()
    return fig_bytes(fig), rows


def relaxation_figure(study):
    """A uniform box's physics, the relaxation dv_j(t) = <v_d,j> - <v_g> of every phase against
    the exact one, from the runs' "outputs" (the dustybox scene's --outputs), the residual
    under it."""
    series = []
    for key, runs in groups(study).items():
        run = finest(study, runs)
        outs = [o for o in run["summary"].get("outputs", []) if "dv_mean" in o] if ok(run) else []
        if outs:
            series.append((key, outs))
    if not series:
        return None, []
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(6.4, 5.0), sharex=True,
                                      gridspec_kw={"height_ratios": [2, 1]})
    rows = []
    for k, (key, outs) in enumerate(series):
        phases = len(outs[0]["dv_mean"])
        for j in range(phases):
            t = [o["t"] for o in outs]
            sim = [o["dv_mean"][j] for o in outs]
            exact = [o["dv_exact"][j] for o in outs]
            name = (key or "run") + (f", phase {j + 1}" if phases > 1 else "")
            colour = f"C{(k * phases + j) % 10}"
            if k == 0:
                top.plot(t, exact, "-", color="black", lw=1, label="exact" if j == 0 else None)
            top.plot(t, sim, "o", ms=3, mfc="none", color=colour, label=f"{name}: <v_d> − <v_g>")
            bottom.plot(t, [a - b for a, b in zip(sim, exact)], "o-", ms=3, color=colour)
            rows += [{"group": key, "phase": j + 1, "t": a, "dv_mean": b, "dv_exact": c}
                     for a, b, c in zip(t, sim, exact)]
    top.set_yscale("log")
    top.set_ylabel("Δv [code velocity]", fontsize=8)
    top.legend(fontsize=7)
    bottom.set_ylabel("Δv − exact", fontsize=8)
    bottom.set_xlabel("t [code time]", fontsize=8)
    bottom.axhline(0.0, color="grey", lw=0.5)
    for a in (top, bottom):
        a.grid(True, alpha=0.3)
        a.tick_params(labelsize=7)
    top.set_title(f"{study['name']}: drag relaxation (the box is uniform)", fontsize=9)
    fig.tight_layout()
    return fig_bytes(fig), rows


def species_cost_figure(study):
    """Cost against species count, per method, from a timed study with a "species" axis, beside
    the economy of one run: N single-species runs of the same method cost N times its N = 1 run.
    Returns (png, rows) with each method's time, its N = 1 time times N, and their ratio."""
    if not study.get("timed") or not any(a["name"] == "species" for a in study["axes"]):
        return None, []
    by_method = {}
    for run in study["runs"]:
        if ok(run) and run["labels"].get("species", "").isdigit():
            method = run["labels"].get("method", "")
            by_method.setdefault(method, []).append((int(run["labels"]["species"]),
                                                     solver_seconds(run)))
    rows = []
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for k, (method, pts) in enumerate(sorted(by_method.items())):
        pts.sort()
        one = dict(pts).get(1)
        ns, ts = zip(*pts)
        ax.loglog(ns, ts, "o-", color=f"C{k}", label=f"{method or 'run'}: one run of N species")
        if one:
            ax.loglog(ns, [n * one for n in ns], ":", color=f"C{k}",
                      label=f"{method or 'run'}: N single-species runs (N × its N = 1)")
        rows += [{"method": method, "species": n, "solver_seconds": t,
                  "n_single_runs_seconds": n * one if one else None,
                  "economy": n * one / t if one and t > 0 else None} for n, t in pts]
    if not rows:
        plt.close(fig)
        return None, []
    # The two methods at the same N: how much a particle set per species costs.
    one_fluid = {n: t for n, t in by_method.get("onefluid", [])}
    for r in rows:
        if r["method"] == "twofluid" and one_fluid.get(r["species"]):
            r["over_onefluid"] = r["solver_seconds"] / one_fluid[r["species"]]
    ax.set_xlabel("species N")
    ax.set_ylabel("solver time [s] (its passes, one thread)")
    ax.set_title(f"{study['name']}: cost against species count (timed one at a time)", fontsize=9)
    ax.legend(fontsize=7)
    ax.grid(True, which="both", alpha=0.3)
    return fig_bytes(fig), rows


def work_precision(study):
    """Wall time against error per group (method), and the cheapest group at each accuracy: for
    a timed study only, whose runs ran one at a time with nothing beside them (Study::timed);
    the times of runs that shared the machine say little."""
    if (not study.get("timed") or not study["resolution"] or len(groups(study)) < 2
            or not study["checks"]):
        return None, [], []
    field, norm = next(((c["field"], c["norm"]) for c in study["checks"]
                        if c["kind"] in ("order", "bound") and c["field"]), (None, None))
    if field is None:
        return None, [], []
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    rows = []
    x_name = ""
    for key, runs in groups(study).items():
        good = [r for r in runs if ok(r) and error(r, field, norm)]
        if not good:
            continue
        scale, _ = error_scale(study, good[0], field)
        x_name = normalised_name(study, good[0], field, norm)
        pts = sorted((error(r, field, norm) / scale, solver_seconds(r), r["summary"]["wall_seconds"])
                     for r in good)
        ax.loglog([p[0] for p in pts], [max(p[1], 1e-4) for p in pts], "o-", label=key)
        rows += [{"group": key, "error": e, "solver_seconds": t, "wall_seconds": w}
                 for e, t, w in pts]
    cheapest = []
    if rows:
        lo = math.floor(math.log10(min(r["error"] for r in rows)))
        hi = math.ceil(math.log10(max(r["error"] for r in rows)))
        for k in range(lo + 1, hi + 1):
            target = 10.0 ** k
            best = min((r for r in rows if r["error"] <= target), key=lambda r: r["solver_seconds"],
                       default=None)
            if best:
                cheapest.append({"target": target, "group": best["group"], "measure": x_name,
                                 "solver_seconds": best["solver_seconds"], "error": best["error"]})
    ax.set_xlabel(x_name if rows else f"{norm}({field})")
    ax.set_ylabel("solver time [s] (its passes, one thread)")
    ax.set_title(f"{study['name']}: work against precision (runs timed one at a time, "
                 "one thread)", fontsize=9)
    ax.legend(fontsize=7)
    ax.grid(True, which="both", alpha=0.3)
    return fig_bytes(fig), rows, cheapest


SCALING_CSV = os.path.join(os.path.dirname(HERE), "benchmarks", "baseline", "scaling.csv")


def scaling_figure(path):
    """Cost per particle per call of each 3D pass against N (benchmarks/scaling.py's CSV), one
    and two threads, with the fitted exponents; (None, None, []) without the file."""
    if not path or not os.path.exists(path):
        return None, None, []
    with open(path) as f:
        rows = list(csv.DictReader(f))
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    fits = []
    for k, name in enumerate(dict.fromkeys(r["pass"] for r in rows)):
        for threads, style in (("1", "-"), ("2", "--")):
            mine = [r for r in rows if r["pass"] == name and r["threads"] == threads]
            pts = [r for r in mine if float(r["particles"]) > 0]  # particles = 0: the fit
            if not pts:
                continue
            ns = [float(r["particles"]) for r in pts]
            ts = [float(r["ns_per_particle"]) for r in pts]
            alpha = next((float(r["alpha"]) for r in mine if r["alpha"]), float("nan"))
            # Outside the target 1.0 +- 0.1: flagged, with which way (below: a fixed cost that
            # small N does not amortise; above: worse than O(N)).
            flag = "" if abs(alpha - 1.0) <= 0.1 else (
                "below the target" if alpha < 0.9 else "ABOVE the target: worse than O(N)")
            fits.append({"pass": name, "threads": threads, "alpha": alpha, "flag": flag})
            ax.loglog(ns, ts, style + "o", color=f"C{k}", ms=4,
                      label=f"{name}, {threads} thread{'s' if threads != '1' else ''}, α = {alpha:.3f}")
    ax.set_xlabel("particles N")
    ax.set_ylabel("ns per particle per call")
    ax.set_title("3D passes: cost per particle against N (flat = O(N))")
    ax.legend(fontsize=7)
    png = fig_bytes(fig)
    return png, rows, fits


def scaling_measured(rows):
    """When and where the scaling data were measured (its 'measured' column)."""
    dates = sorted({r.get("measured") or "" for r in rows} - {""})
    return "; ".join(dates) or "an unrecorded date and machine"
