#!/usr/bin/env python3
"""Renders `multigrain verify` results (results.json) into the validation report.

Usage: render.py RESULTS_JSON OUT_DIR [SCALING_CSV]

Writes OUT_DIR/index.html (self-contained: figures embedded), OUT_DIR/report.md (figures as
files under figures/), and under data/ the numbers behind every figure as CSV. SCALING_CSV
(default: the committed benchmarks/baseline/scaling.csv, if present) is the pass-scaling data
of benchmarks/scaling.py, plotted in a performance section. Every file is
written to a temporary name and renamed, so an interrupted render leaves the previous report.
"""
import base64
import bisect
import csv
import io
import json
import math
import os
import shutil
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import jinja2  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))


def write_atomically(path, data, mode="w"):
    folder = os.path.dirname(path) or "."
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=".tmp-")
    try:
        with os.fdopen(fd, mode) as f:
            f.write(data)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def group_key(study, run):
    """The labels of a run without the resolution axis's (a curve of a figure)."""
    parts = [f"{a['name']}={run['labels'][a['name']]}" for a in study["axes"]
             if a["name"] != study["resolution"]]
    return " ".join(parts)


def groups(study):
    out = {}
    for run in study["runs"]:
        out.setdefault(group_key(study, run), []).append(run)
    return out


def ok(run):
    return "failed" not in run["summary"]


def error(run, field, norm):
    if not ok(run):
        return None
    e = run["summary"]["errors"].get(field)
    return None if e is None else e.get(norm)


def matches(run, where):
    return all(run["labels"].get(k) == v for k, v in where.items())


def peer_rows(study):
    """Each peer's number beside ours from the run its labels name (none: the last run)."""
    out = []
    for p in study.get("peers", []):
        where = p.get("where") or {}
        runs = [r for r in study["runs"] if matches(r, where)] if where else study["runs"][-1:]
        ours = error(runs[-1], p["field"], p["norm"]) if runs else None
        out.append(dict(p, ours=ours,
                        run=" ".join(f"{k}={v}" for k, v in sorted(where.items()))))
    return out


def finest(study, runs):
    good = [r for r in runs if ok(r) and "resolution" in r]
    if not good:
        return runs[-1]
    return max(good, key=lambda r: r["resolution"])


def fig_bytes(fig):
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, bbox_inches="tight")
    plt.close(fig)
    return buf.getvalue()


def order_checks(study):
    return [c for c in study["checks"] if c["kind"] == "order"]


def resolution_label(study):
    """What the resolution axis holds: N^(1/nu) for particle counts, the inverse of a step
    size, or the swept parameter itself."""
    axis = study["resolution"]
    if axis == "n":
        nu = study.get("resolved_dims") or 0
        dims = [r["summary"].get("dim") for r in study["runs"] if ok(r)]
        nu = nu or (dims[0] if dims else 1)
        return f"N^(1/{nu}), N the particle count" if nu != 1 else "N, the particle count"
    if study.get("resolution_inverted"):
        return f"1/{axis}"
    return axis


def refinement_rates(rows):
    """The observed order at every refinement, log(e_i/e_i+1)/log(r_i+1/r_i), per group and
    field of the convergence data (ours only), as a table row per refinement."""
    out = []
    series = {}
    for r in rows:
        if r.get("code"):
            continue
        series.setdefault((r["group"], r["field"], r["norm"]), []).append((r["resolution"],
                                                                           r["error"]))
    for (group, field, norm), pts in series.items():
        pts.sort()
        for (r0, e0), (r1, e1) in zip(pts, pts[1:]):
            rate = (math.log(e0 / e1) / math.log(r1 / r0)
                    if e0 > 0 and e1 > 0 and r1 != r0 else None)
            out.append({"group": group, "field": field, "norm": norm, "from": r0, "to": r1,
                        "error_from": e0, "error_to": e1, "rate": rate})
    return out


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


def grain_sizes_um(params):
    """The settling scene's grain radii in µm, as it derives them from its parameters."""
    if params.get("sizes"):
        text = params["sizes"]
        if ":" in text:
            a, b, n = (float(v) for v in text.split(":"))
            n = int(n)
            return [a + (b - a) * i / (n - 1) if n > 1 else a for i in range(n)]
        return [float(v) for v in text.split(",")]
    smin, smax, n = float(params["smin"]), float(params["smax"]), int(params["species"])
    return [smin * (smax / smin) ** (i / (n - 1)) if n > 1 else smin for i in range(n)]


def size_text(um):
    return f"{um / 1000:.3g} mm" if um >= 1000 else f"{um:.3g} µm"


def field_label(study, run, field):
    """A field's name as a reader knows it: ε_j with its grain size for settling."""
    if study["scene"] == "settling" and field == "rho":
        return "ρ (mixture) [ρ_g0]"
    if study["scene"] == "settling" and field.startswith("rho_d") and field[5:].isdigit():
        return field_label(study, run, "eps" + field[5:]).replace("ε_", "ρ_d,")
    if study["scene"] == "settling" and field.startswith("eps") and field[3:].isdigit():
        j = int(field[3:])
        params = run["summary"].get("params", {})
        try:
            return f"ε_{j} ({size_text(grain_sizes_um(params)[j - 1])})"
        except (KeyError, ValueError, IndexError, ZeroDivisionError):
            return f"ε_{j}"
    return field


def axis_units(study):
    """The coordinate's and the time's units: the settling scene's code units are H and 1/Ω
    (time also in orbits, 2π/Ω); the other scenes' are their own code units (see their help)."""
    if study["scene"] in ("settling", "settling-gas"):
        return "H", lambda t: f"t = {t:.4g}/Ω = {t / (2 * math.pi):.3g} orbits"
    return "code units", lambda t: f"t = {t:.4g}"


def error_scale(study, run, field):
    """The scale an error of `field` is divided by on the report's error axes, and its name:
    a linear wave's amplitude (v in A c_s, rho in A times its background), a shock tube's left
    density, a box's initial velocity difference, a diffusion's central dust fraction; (1.0,
    "") where the field is dimensionless already (settling's eps_j) or has no natural scale."""
    params = run["summary"].get("params") or {}
    scene = study["scene"]

    def num(name, k=0):
        try:
            return float(str(params[name]).split(",")[k])
        except (KeyError, ValueError, IndexError):
            return None

    if scene in ("soundwave", "dustywave") and num("amp"):
        amp = num("amp")
        if field.startswith("v") and num("cs"):
            return amp * num("cs"), "A c_s"
        if field == "rho_g" and num("rhog"):
            return amp * num("rhog"), "A ρ_g0"
        if field.startswith("rho_d") and num("rhod"):
            j = int(field[5:]) - 1 if field[5:].isdigit() else 0
            rhod = num("rhod", j) or num("rhod")
            return amp * rhod, "A ρ_d0"
    if scene in ("sod", "dustyshock") and field.startswith("rho") and num("rhoL"):
        return num("rhoL"), "ρ_L"
    if scene == "diffusion" and field.startswith("eps") and num("eps"):
        return num("eps"), "ε_0"
    if scene == "dustybox" and field.startswith("v") and params.get("vd") is not None:
        vg = num("vg") or 0.0
        vd = [float(x) for x in str(params["vd"]).split(",") if x]
        dv = max((abs(x - vg) for x in vd), default=0.0)
        if dv > 0:
            return dv, "Δv_0"
    return 1.0, ""


def normalised_name(study, run, field, norm):
    """"L1(v_g)/(A c_s)": the norm, the field as a reader knows it, and its scale."""
    _, text = error_scale(study, run, field)
    name = f"{norm}({field_label(study, run, field)})"
    return f"{name}/({text})" if " " in text else (f"{name}/{text}" if text else name)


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


def solver_seconds(run):
    """A run's work: the seconds of its solver passes (pass_seconds; "a.b" entries are parts of
    "a"), without the set-up and the exact solution's evaluation (the settling reference's
    integration would dominate a small run); its wall time where the passes are not given."""
    passes = run["summary"].get("pass_seconds") or {}
    total = sum(v for k, v in passes.items() if "." not in k)
    return total if total > 0 else run["summary"]["wall_seconds"]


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


def write_csv(path, rows):
    if not rows:
        return
    names = []
    for r in rows:
        for k in r:
            if k not in names:
                names.append(k)
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=names)
    w.writeheader()
    for r in rows:
        w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in names})
    write_atomically(path, buf.getvalue())


def run_rows(study):
    rows = []
    for run in study["runs"]:
        s = run["summary"]
        row = dict(run["labels"])
        if ok(run):
            row.update(particles=s["particles"], steps=s["steps"], wall_seconds=s["wall_seconds"],
                       resolution=run.get("resolution"))
            for field, e in sorted(s["errors"].items()):
                for norm in ("L1", "L2", "Linf"):
                    row[f"{field}_{norm}"] = e.get(norm)
            for q in ("mass", "momentum", "energy"):
                row[f"drift_{q}"] = s["conservation"].get(q)
            dust = s["conservation"].get("dust_mass") or []
            row["drift_dust_mass"] = max(dust) if dust else None
        else:
            row["failed"] = s["failed"]
        row["command"] = run["command"]
        rows.append(row)
    return rows


def is_stress(study):
    return any(c["kind"] == "sane" for c in study["checks"])


def stress_rows(results):
    """The stress matrix as one table: a row per cell (run) of every study with a 'sane' check,
    with what each cell must keep and its verdict from the checks that judged it."""
    rows = []
    for study in results["studies"]:
        if not is_stress(study):
            continue
        for run in study["runs"]:
            key = " ".join(f"{a['name']}={run['labels'][a['name']]}" for a in study["axes"])
            judged = [c for c in study["checks"] if c["group"] == key]
            s = run["summary"]
            row = {"study": study["name"], "cell": key,
                   "params": " ".join(f"--{k} {v}" for k, v in sorted(run["params"].items())
                                      if study["params"].get(k) != v),
                   "finished": "failed" not in s}
            if row["finished"]:
                fractions = s.get("dust_fractions") or {}
                row["min_eps"] = fractions.get("min_eps")
                row["max_total"] = fractions.get("max_total")
                row["drift_momentum"] = s["conservation"].get("momentum")
                dust = s["conservation"].get("dust_mass") or []
                row["drift_dust_mass"] = max(dust) if dust else None
            else:
                row["failed"] = s["failed"]
            errors = [c for c in judged if c["kind"] == "bound"]
            row["error"] = "; ".join(f"{c['norm']} {c['field']} {fmt_number(c['measured'])} "
                                     f"≤ {fmt_number(c['expected'])}" for c in errors) or "–"
            row["worst_use"] = max((c["bound_use"] for c in judged
                                    if c.get("bound_use") is not None), default=None)
            row["passed"] = bool(judged) and all(c["passed"] for c in judged)
            rows.append(row)
    return rows


def fmt_number(x, digits=3):
    if x is None or isinstance(x, jinja2.Undefined):
        return "–"
    if isinstance(x, bool):
        return str(x)
    if isinstance(x, (int,)) or (isinstance(x, float) and x == int(x) and abs(x) < 1e6):
        return f"{x:g}"
    return f"{x:.{digits}g}"


def check_text(c):
    if c["measured"] is None:
        return "–"
    if c["kind"] == "order":
        return f"{c['measured']:.2f} ± {c['uncertainty']:.2f}"
    return fmt_number(c["measured"])


def use_text(c):
    """measured / bound (bound / measured for a lower bound; |order - expected| / half-width for
    an order): how much of its bound a check uses; '–' where that means nothing."""
    use = c.get("bound_use")
    if use is None:
        return "–"
    return f"{use:.2f}"


def measured_text(c):
    """A non-order check's measurement as the summary table shows it, with its run group."""
    group = f" [{c['group']}]" if c["group"] else ""
    if c["kind"] == "conservation":
        return f"{c['field']} drift {check_text(c)}{group}"
    if c["kind"] == "same_across_runs":
        what = f"{c['norm']} {c['field']}" if c["field"] else "all errors"
        return f"{what} rel. difference {check_text(c)}{group}"
    return f"{c['norm']} {c['field']} {check_text(c)}{group}"


# The paper's figures (Hutchison, Price & Laibe 2018) and the studies that reproduce each.
PAPER_FIGURES = [
    ("Fig. 1", "one species split into ten equal ones behaves as one",
     ["diffusion-equal-split", "dustywave-onefluid-equal-split", "dustyshock-onefluid-equal-split"]),
    ("Figs. 2-3", "ten grain sizes settling in a disc column",
     ["settling-1d", "settling-1d-limited", "settling-1d-800", "settling-3d",
      "settling-3d-limited", "settling-3d-phantom", "settling-3d-limited-16", "settling-1d-3200",
      "settling-3d-phantom-full"]),
    ("Fig. 4", "two-fluid DUSTYWAVE with velocity reconstruction off, linear, mc",
     ["dustywave-twofluid-reconstruct"]),
    ("Fig. 5", "two-fluid DUSTYSHOCK with reconstruction, and the steady finite-drag shock",
     ["dustyshock-twofluid", "dustyshock-steady"]),
]
TOPICS = [("gas", "Gas"), ("onefluid", "One-fluid dust"), ("twofluid", "Two-fluid dust"),
          ("settling", "Settling"), ("peers", "Beside other codes"), ("stress", "Stress matrix"),
          ("performance", "Performance: work against precision, cost against species"),
          ("other", "Other")]


def paper_figure_rows(results):
    """Each of the paper's figures: what its text claims, what our runs measure, and the command
    that draws ours; a figure whose studies did not run is left out."""
    studies = {st["name"]: st for st in results["studies"]}

    def summary(name, **labels):
        st = studies.get(name)
        runs = [r for r in (st or {}).get("runs", []) if ok(r) and matches(r, labels)]
        return finest(st, runs)["summary"] if runs else None

    def checks(name, kind):
        return [c for c in (studies.get(name) or {}).get("checks", []) if c["kind"] == kind]

    def pct(x):
        return "–" if x is None else f"{100 * x:.2g} %"

    rows = []
    split = [(n, max((c["measured"] for c in checks(n, "same_fields")), default=None))
             for n in PAPER_FIGURES[0][2] if n in studies]
    if split:
        rows.append({"figure": "Fig. 1", "paper": "ten equal sub-species evolve as the one species "
                     "they split (diffusion, wave, shock)",
                     "ours": "; ".join(f"{n}: fields differ by {fmt_number(v)} of their maximum"
                                       for n, v in split),
                     "command": studies[split[0][0]]["command"].replace(
                         f"'^{split[0][0]}$'", "'equal-split'")})
    col = summary("settling-3d-limited")
    if col and col.get("front_rel_error"):
        fronts = col["front_rel_error"]
        sizes = grain_sizes_um(col.get("params", {}))
        rows.append({"figure": "Fig. 2", "paper": "ten grain sizes settle in the 3D column, each "
                     "to its own front",
                     "ours": "settling-3d-limited (8 across, 15 orbits), the fronts that have "
                     "fallen 15 particle spacings or more, against the reference, per cent of "
                     "their fall: " + ", ".join(
                         f"{size_text(a)} {100 * f:+.2g}" for a, f, r, fallen in
                         zip(sizes, fronts, col.get("front_resolved", [1] * len(fronts)),
                             col.get("front_fallen_spacings", [15] * len(fronts)))
                         if r and fallen >= 15) + " (the cross-section: the study's section "
                     "figure)",
                     "command": studies["settling-3d-limited"]["command"]})
    parts = []
    for name, labels in (("settling-1d", {}), ("settling-3d-phantom", {"n": "16"}),
                         ("settling-3d-limited", {})):
        sm = summary(name, **labels)
        errs = (sm or {}).get("rho_d_error_of_peak")
        if errs:
            at = "".join(f" {k} = {v}" for k, v in labels.items())
            parts.append(f"{name}{at}: {pct(max(errs[:-1]))} for all but the largest, "
                         f"{pct(errs[-1])} for the largest")
    if parts:
        rows.append({"figure": "Fig. 3", "paper": "dust densities within a few per cent of the "
                     "reference except for the largest grains",
                     "ours": "L1(ρ_d,j) / its reference peak: " + "; ".join(parts),
                     "command": "multigrain verify --only '^settling-(1d|3d-phantom|3d-limited)$'"})
    wave = [(rec, summary("dustywave-twofluid-reconstruct", drag="explicit", reconstruct=rec,
                          n="100")) for rec in ("off", "linear", "mc")]
    if all(w for _, w in wave):
        amp = float(wave[0][1]["params"].get("amp", 1e-4))
        rows.append({"figure": "Fig. 4", "paper": "without reconstruction the drag over-damps the "
                     "wave at low resolution; reconstruction removes it",
                     "ours": "L1(v_g)/(A c_s) at 100 per wavelength, explicit drag: " + ", ".join(
                         f"{rec} {fmt_number(w['errors']['v_g']['L1'] / amp)}" for rec, w in wave),
                     "command": studies["dustywave-twofluid-reconstruct"]["command"]})
    shock = [(rec, summary("dustyshock-twofluid", reconstruct=rec)) for rec in ("off", "linear", "mc")]
    if all(w for _, w in shock):
        rows.append({"figure": "Fig. 5", "paper": "within a few per cent of the perfect-coupling "
                     "solution",
                     "ours": "L1(v_g) over |x| < 0.5 (velocities of order 1), overshoot of the "
                     "plateau (gas): " + ", ".join(
                         f"{rec} {pct(w['errors']['v_g']['L1'])}, {pct(w['shock_overshoot'][0])}"
                         for rec, w in shock),
                     "command": studies["dustyshock-twofluid"]["command"]})
    return rows


def topic_of(study):
    """The topic a study belongs to, by its scene and name."""
    name, scene = study["name"], study["scene"]
    if name.startswith("stress-"):
        return "stress"
    if name.startswith(("work-precision-", "cost-")):
        return "performance"
    if "phantom" in name:
        return "peers"
    if scene in ("soundwave", "sod", "settling-gas"):
        return "gas"
    if scene == "settling":
        return "settling"
    if scene == "diffusion" or "onefluid" in name:
        return "onefluid"
    if scene in ("dustybox", "dustywave", "dustyshock", "dustyshock-steady"):
        return "twofluid" if name != "thread-invariance" else "other"
    return "other"


def contents(sections):
    """The contents: the paper's figures first, then every study by topic."""
    present = {s["study"]["name"] for s in sections}
    figures = [{"figure": f, "what": what, "studies": [n for n in names if n in present]}
               for f, what, names in PAPER_FIGURES]
    topics = []
    for key, title in TOPICS:
        names = [s["study"]["name"] for s in sections if s["topic"] == key]
        if names:
            topics.append({"id": "topic-" + key, "title": title, "studies": names})
    return {"figures": [f for f in figures if f["studies"]], "topics": topics}


def render(results_path, out, scaling_csv=SCALING_CSV):
    """Renders into a staging folder inside `out` and moves the files into place only once
    all of them are written: a render that fails leaves the previous report whole."""
    os.makedirs(out, exist_ok=True)
    stage = tempfile.mkdtemp(dir=out, prefix=".render-")
    try:
        render_into(results_path, stage, scaling_csv)
        for sub in ("figures", "data"):
            os.makedirs(os.path.join(out, sub), exist_ok=True)
            for name in sorted(os.listdir(os.path.join(stage, sub))):
                os.replace(os.path.join(stage, sub, name), os.path.join(out, sub, name))
        # The pages last: until they move, the previous pages stand.
        for name in ("report.md", "index.html"):
            os.replace(os.path.join(stage, name), os.path.join(out, name))
    finally:
        shutil.rmtree(stage, ignore_errors=True)


def study_figures(study):
    """Every figure of one study: [(kind, png, rows)], the economy rows and the cheapest method
    at each accuracy. A function of the study alone, so that studies render in parallel."""
    out = [(kind, png, rows) for kind, (png, rows) in (
        ("convergence", convergence_figure(study)),
        ("profile", profile_figure(study)),
        ("section", section_figure(study)),
        ("dust-density", dust_density_figure(study)),
        ("fronts", fronts_figure(study)),
        ("relaxation", relaxation_figure(study)),
        ("cost", species_cost_figure(study)))]
    economy = out[-1][2]
    png, rows, cheapest = work_precision(study)
    out.append(("work-precision", png, rows))
    return out, economy, cheapest


def all_study_figures(studies):
    """study_figures of every study, over the machine's cores (matplotlib draws on one); the
    same bytes as one after the other."""
    workers = min(len(studies), os.cpu_count() or 1)
    if workers <= 1:
        return [study_figures(s) for s in studies]
    import concurrent.futures
    with concurrent.futures.ProcessPoolExecutor(max_workers=workers) as pool:
        return list(pool.map(study_figures, studies))


def render_into(results_path, out, scaling_csv):
    with open(results_path) as f:
        results = json.load(f)
    os.makedirs(os.path.join(out, "figures"), exist_ok=True)
    os.makedirs(os.path.join(out, "data"), exist_ok=True)
    sections = []
    drawn = all_study_figures(results["studies"])
    for study, (kinds, economy, cheapest) in zip(results["studies"], drawn):
        name = study["name"]
        figures = []
        conv_rows = []
        for kind, png, rows in kinds:
            if png:
                if kind == "convergence":
                    conv_rows = rows
                figures.append({"kind": kind, "png": png, "file": f"figures/{name}-{kind}.png",
                                "data": f"data/{name}-{kind}.csv"})
                write_csv(os.path.join(out, "data", f"{name}-{kind}.csv"), rows)
        for fig in figures:
            # Wide: many panels (drawn a row each on the page); the rest go two to a row.
            fig["wide"] = fig["kind"] in ("profile", "section", "dust-density", "fronts")
            write_atomically(os.path.join(out, fig["file"]), fig["png"], "wb")
            fig["uri"] = "data:image/png;base64," + base64.b64encode(fig["png"]).decode()
        write_csv(os.path.join(out, "data", f"{name}-runs.csv"), run_rows(study))
        # Offsets removed before comparing (a linear wave's SPH lattice density), as their own
        # figure: from the finest run.
        last = finest(study, study["runs"]) if study["runs"] else None
        offsets = [] if not last or not ok(last) else [
            (field, e["offset"]) for field, e in sorted(last["summary"]["errors"].items())
            if e.get("offset")]
        orders = [c for c in study["checks"] if c["kind"] == "order"]
        bounds = [c for c in study["checks"] if c["kind"] != "order"]
        if is_stress(study):
            # One line in the summary; the cells are in the stress table.
            uses = [c["bound_use"] for c in study["checks"] if c.get("bound_use") is not None]
            expect = (f"every one of {len(study['runs'])} cells finishes with no NaN, eps_j in "
                      "[0, 1), conservation and the exact-solution error within their bounds "
                      "(the stress table)")
            error = f"largest share of a bound used: {fmt_number(max(uses)) if uses else '–'}"
        else:
            expect = "; ".join(c["description"] for c in study["checks"])
            error = "; ".join(measured_text(c) for c in bounds) or "–"
        sections.append({
            "study": study, "figures": figures, "cheapest": cheapest, "topic": topic_of(study),
            "economy": economy, "stress": is_stress(study),
            "rates": refinement_rates(conv_rows),
            "peers": peer_rows(study),
            "runs_csv": f"data/{name}-runs.csv", "offsets": offsets,
            "order_text": "; ".join(f"{c['field']} {check_text(c)}" for c in orders) or "–",
            "error_text": error,
            "expect_text": expect,
            "steps": sum(r["summary"].get("steps", 0) for r in study["runs"]),
        })
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(os.path.join(HERE, "templates")),
                             autoescape=jinja2.select_autoescape(["html"]),
                             trim_blocks=True, lstrip_blocks=True)
    env.filters["num"] = fmt_number
    env.filters["check"] = check_text
    env.filters["use"] = use_text
    # A Markdown table cell: a '|' in the text (|x| <= b) would end the cell.
    env.filters["cell"] = lambda text: str(text).replace("|", "\\|")
    external = []
    for k, entry in enumerate(results.get("external", [])):
        for snap in entry["check"]["snapshots"]:
            external.append({"source": entry["source"], "command": entry.get("command", ""),
                             "problem": entry["check"]["problem"], "snap": snap})
    write_csv(os.path.join(out, "data", "external-snapshots.csv"), [
        {"source": e["source"], "file": e["snap"]["file"], "problem": e["problem"],
         "t": e["snap"]["t"], "field": field, "L1": n["L1"], "L2": n["L2"], "Linf": n["Linf"],
         "offset": n.get("offset")}
        for e in external for field, n in sorted(e["snap"]["errors"].items())])
    scaling = None
    png, rows, fits = scaling_figure(scaling_csv)
    if png:
        scaling = {"file": "figures/scaling.png", "data": "data/scaling.csv", "fits": fits,
                   "measured": scaling_measured(rows),
                   "uri": "data:image/png;base64," + base64.b64encode(png).decode()}
        write_atomically(os.path.join(out, scaling["file"]), png, "wb")
        write_csv(os.path.join(out, scaling["data"]), rows)
    stress = stress_rows(results)
    if stress:
        write_csv(os.path.join(out, "data", "stress-matrix.csv"), stress)
    # The page in the contents' order: by topic (the paper's figures link into them).
    order = {key: k for k, (key, _) in enumerate(TOPICS)}
    sections.sort(key=lambda s: order[s["topic"]])
    # Known deviations: every check marked as a known failure, and every bound set within 10 %
    # of its measurement, each with its reason, in one list.
    deviations = [{"study": sec["study"]["name"], "check": c["description"],
                   "kind": "known failure" if c.get("known_failure") else "bound within 10 %",
                   "why": c["reason"] + (f" ({c['known_failure']})" if c.get("known_failure")
                                         else f" (within 10 % because: {c['tight_reason']})"),
                   "measured": check_text(c)}
                  for sec in sections for c in sec["study"]["checks"]
                  if c.get("known_failure") or c.get("tight_reason")]
    context = {"results": results, "sections": sections, "external": external,
               "paper_rows": paper_figure_rows(results),
               "deviations": deviations,
               "contents": contents(sections), "topics": TOPICS,
               "stress": stress,
               "scaling": scaling,
               "passed": sum(1 for s in results["studies"] if s["passed"]),
               "total": len(results["studies"]),
               "wall": sum(s["wall_seconds"] for s in results["studies"])}
    write_atomically(os.path.join(out, "index.html"),
                     env.get_template("index.html.j2").render(**context))
    write_atomically(os.path.join(out, "report.md"),
                     env.get_template("report.md.j2").render(**context))


if __name__ == "__main__":
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    render(sys.argv[1], sys.argv[2], *sys.argv[3:])
