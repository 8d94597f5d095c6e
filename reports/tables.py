"""The report's tables and texts: the runs and the stress matrix as rows, how a check's
measurement is written, the paper's figures against its text, the contents by topic."""
import jinja2

from results_view import *  # noqa: F401,F403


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
