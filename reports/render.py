#!/usr/bin/env python3
"""Renders `multigrain verify` results (results.json) into the validation report.

Usage: render.py RESULTS_JSON OUT_DIR [SCALING_CSV]

Writes OUT_DIR/index.html (self-contained: figures embedded), OUT_DIR/report.md (figures as
files under figures/), and under data/ the numbers behind every figure as CSV. SCALING_CSV
(default: the committed benchmarks/baseline/scaling.csv, if present) is the pass-scaling data
of benchmarks/scaling.py, plotted in a performance section. Every file is
written to a temporary name and renamed, so an interrupted render leaves the previous report.
The figures are figures.py's, the tables and texts tables.py's, both reading results through
results_view.py.
"""
import base64
import io
import json
import os
import shutil
import sys
import tempfile

import jinja2

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from results_view import *  # noqa: E402,F401,F403
from figures import *  # noqa: E402,F401,F403
from tables import *  # noqa: E402,F401,F403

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
