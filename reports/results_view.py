"""What the report reads from `multigrain verify` results: a study's run groups, errors,
resolutions and refinement rates, and how fields, units and error scales are named."""
import math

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


def solver_seconds(run):
    """A run's work: the seconds of its solver passes (pass_seconds; "a.b" entries are parts of
    "a"), without the set-up and the exact solution's evaluation (the settling reference's
    integration would dominate a small run); its wall time where the passes are not given."""
    passes = run["summary"].get("pass_seconds") or {}
    total = sum(v for k, v in passes.items() if "." not in k)
    return total if total > 0 else run["summary"]["wall_seconds"]


def is_stress(study):
    return any(c["kind"] == "sane" for c in study["checks"])
