#!/usr/bin/env python3
"""Tests of render.py on hand-made results: every file is written, verdicts (pass and FAIL)
reach the summary, figures are embedded, the CSVs hold the numbers they were given, the
cheapest method at each accuracy is the one with least wall time, and expected slopes are
drawn only where an order is promised.

Over 400 lines: every test renders hand-made results built by the same few helpers (run,
study, check) and reads the files back; split, each file would repeat them."""
import csv
import json
import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import render  # noqa: E402


def run(labels, n, err, wall, profile=False):
    summary = {"particles": n, "steps": 10, "wall_seconds": wall, "dim": 1,
               "errors": {"v_g": {"L1": err, "L2": err, "Linf": 2 * err}},
               "conservation": {"mass": 0.0, "momentum": 1e-16, "energy": None, "dust_mass": []}}
    if profile:
        xs = [i / 10 for i in range(10)]
        summary["profiles"] = {"coordinate": "x", "t": 1.0, "fields": {
            "v_g": {"coordinate": xs, "simulated": [x + err for x in xs], "exact": xs,
                    "offset": 0.0}}}
    return {"labels": labels, "params": {}, "command": "multigrain run s", "from_cache": False,
            "resolution": n, "summary": summary}


def study(name, passed, runs, checks, axes, timed=False):
    return {"timed": timed, "name": name, "scene": "soundwave", "summary": name + " summary", "set": "quick",
            "params": {}, "resolution": "n", "resolved_dims": 0, "profile_fields": ["v_g"],
            "profile_where": {}, "peers": [], "axes": axes, "passed": passed,
            "wall_seconds": sum(r["summary"]["wall_seconds"] for r in runs),
            "command": "multigrain verify --only x", "runs": runs, "checks": checks}


def check(kind, passed, measured, group="", expected=2.0):
    return {"kind": kind, "description": f"{kind} check", "field": "v_g", "norm": "L1",
            "expected": expected, "tolerance": 0.2, "where": {}, "reason": "because",
            "group": group, "measured": measured, "uncertainty": 0.01, "passed": passed,
            "detail": ""}


class RenderTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp()
        fast = [run({"method": "a", "n": str(n)}, n, 1.0 / n ** 2, 0.01 * n, n == 100)
                for n in (25, 50, 100)]
        slow = [run({"method": "b", "n": str(n)}, n, 1.0 / n, 0.001 * n, n == 100)
                for n in (25, 50, 100)]
        axes = [{"name": "method", "values": ["a", "b"]}, {"name": "n", "values": ["25", "50", "100"]}]
        results = {"set": "quick", "only": "", "build": "abc", "passed": False, "studies": [
            study("good-study", True, fast + slow,
                  [check("order", True, 2.0, "method=a"), check("bound", True, 1e-4, "method=a")],
                  axes, timed=True),
            study("bad-study", False, [run({}, 10, 0.5, 0.1)],
                  [check("bound", False, 0.5, "", 1e-3)], [])]}
        results["studies"][1]["resolution"] = ""
        self.results = results
        path = os.path.join(self.dir, "results.json")
        with open(path, "w") as f:
            json.dump(results, f)
        render.render(path, self.dir)

    def render_variant(self, results, name):
        """Renders `results` into its own folder `name`; returns its report.md."""
        path = os.path.join(self.dir, name + ".json")
        with open(path, "w") as f:
            json.dump(results, f)
        out = os.path.join(self.dir, name)
        render.render(path, out)
        with open(os.path.join(out, "report.md")) as f:
            return f.read()

    def read(self, name):
        with open(os.path.join(self.dir, name)) as f:
            return f.read()

    def test_scaling_section_plots_the_committed_data(self):
        path = os.path.join(self.dir, "scaling.csv")
        # As benchmarks/scaling.py writes it: the points, then a row with particles = 0 holding
        # the fitted exponent.
        rows = [{"pass": "density", "threads": t, "particles": n, "ms_per_call": 0.0,
                 "ns_per_particle": 100.0 + n / 1e6 if n else 0, "speedup_vs_1_thread": 1.0,
                 "alpha": "" if n else (0.987 if t == 1 else 0.912),
                 "alpha_stderr": ""} for t in (1, 2) for n in (10 ** 3, 10 ** 6, 0)]
        render.write_csv(path, rows)
        out = os.path.join(self.dir, "with-scaling")
        render.render(os.path.join(self.dir, "results.json"), out, path)
        self.assertTrue(os.path.getsize(os.path.join(out, "figures/scaling.png")) > 0)
        with open(os.path.join(out, "data/scaling.csv")) as f:
            self.assertEqual(len(list(csv.DictReader(f))), 6)
        with open(os.path.join(out, "report.md")) as f:
            md = f.read()
        self.assertIn("density (1 thread) 0.987", md)
        self.assertNotIn("density (1 thread) 0.987 (**", md)
        # 0.912 is inside 1.0 +- 0.1; an exponent outside it is flagged.
        self.assertIn("density (2 threads) 0.912", md)
        self.assertNotIn("0.912 (**", md)
        self.assertIn("an unrecorded date and machine, not measured in this run", md)
        rows[5]["alpha"] = 0.814
        for r in rows:
            r["measured"] = "2026-12-17, 2-core VM"
        render.write_csv(path, rows)
        render.render(os.path.join(self.dir, "results.json"), out, path)
        with open(os.path.join(out, "report.md")) as f:
            md = f.read()
        self.assertIn("density (2 threads) 0.814 (**below the target**)", md)
        self.assertIn("Baseline of 2026-12-17, 2-core VM, not measured in this run", md)
        # Without the file: no section, no figure.
        bare = os.path.join(self.dir, "bare")
        render.render(os.path.join(self.dir, "results.json"), bare, os.path.join(self.dir, "none"))
        self.assertFalse(os.path.exists(os.path.join(bare, "figures/scaling.png")))
        with open(os.path.join(bare, "report.md")) as f:
            self.assertNotIn("Performance", f.read())

    def test_every_file_is_written(self):
        for name in ("index.html", "report.md", "figures/good-study-convergence.png",
                     "figures/good-study-profile.png", "figures/good-study-work-precision.png",
                     "data/good-study-runs.csv", "data/good-study-convergence.csv",
                     "data/bad-study-runs.csv"):
            self.assertTrue(os.path.getsize(os.path.join(self.dir, name)) > 0, name)
        self.assertFalse([f for f in os.listdir(self.dir) if f.startswith(".tmp-")])

    def test_verdicts_and_counts_reach_the_summary(self):
        html = self.read("index.html")
        self.assertIn("1 of 2 studies passed", html)
        self.assertIn('class="fail">FAIL', html)
        self.assertIn("bad-study", html)
        self.assertIn("data:image/png;base64,", html)
        md = self.read("report.md")
        self.assertIn("**1 of 2 studies passed**", md)
        self.assertIn("| [bad-study](#bad-study)", md)
        self.assertIn("**FAIL**", md)
        self.assertIn("2.00 ± 0.01", md)

    def test_csv_holds_the_numbers_given(self):
        with open(os.path.join(self.dir, "data/good-study-runs.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), 6)
        self.assertAlmostEqual(float(rows[2]["v_g_L1"]), 1.0 / 100 ** 2)
        self.assertEqual(rows[5]["method"], "b")

    def test_cheapest_method_at_each_accuracy(self):
        _, rows, cheapest = render.work_precision(self.results["studies"][0])
        by_target = {c["target"]: c["group"] for c in cheapest}
        # Error <= 0.1 is reached by b at n = 25 (wall 0.025) and a at n = 25 (1.6e-3, wall
        # 0.25): b is cheaper. Error <= 1e-3 only a reaches.
        self.assertEqual(by_target[0.1], "method=b")
        self.assertEqual(by_target[1e-3], "method=a")
        # Runs that shared the machine (not a timed study) get no work-precision figure.
        untimed = dict(self.results["studies"][0], timed=False)
        self.assertEqual(render.work_precision(untimed), (None, [], []))

    def test_expected_slope_only_for_promised_groups(self):
        png, rows = render.convergence_figure(self.results["studies"][0])
        self.assertIsNotNone(png)
        self.assertEqual({r["group"] for r in rows}, {"method=a", "method=b"})

    def test_a_peer_stands_beside_the_run_its_labels_name(self):
        good = json.loads(json.dumps(self.results["studies"][0]))
        good["peers"] = [{"code": "Other", "field": "v_g", "norm": "L1", "value": 3e-3,
                          "source": "by hand", "where": {"method": "b", "n": "50"}},
                         {"code": "Other", "field": "v_g", "norm": "L1", "value": 7e-4,
                          "source": "by hand", "where": {"method": "b", "n": "100"}}]
        rows = render.peer_rows(good)
        # method b at n = 50 has error 1/50, not the last run's (b, 100: 1/100).
        self.assertAlmostEqual(rows[0]["ours"], 1.0 / 50)
        self.assertAlmostEqual(rows[1]["ours"], 1.0 / 100)
        self.assertEqual(rows[0]["run"], "method=b n=50")
        _, conv = render.convergence_figure(good)
        theirs = [r for r in conv if r.get("code") == "Other"]
        self.assertEqual([(r["resolution"], r["error"]) for r in theirs], [(50, 3e-3), (100, 7e-4)])
        self.assertEqual({r["group"] for r in theirs}, {"method=b"})

    def test_every_group_has_its_own_exact_curve(self):
        def panel(key, exact):
            return (key, None, {"fields": {"v": {"coordinate": [0, 1], "simulated": exact,
                                                 "exact": exact}}})
        # Different exact solutions (drag K = 1 and 10): a curve each; the same: one.
        self.assertEqual(render.groups_with_own_exact(
            [panel("K=1", [0.0, 1.0]), panel("K=10", [0.0, 2.0])], "v"), ["K=1", "K=10"])
        self.assertEqual(render.groups_with_own_exact(
            [panel("a", [0.0, 1.0]), panel("b", [0.0, 1.0])], "v"), ["a"])
        # One solution at particles a little apart (two runs of the same problem): one curve.
        line = [i / 100 for i in range(101)]
        a = ("a", None, {"fields": {"v": {"coordinate": line, "exact": [2 * x for x in line]}}})
        moved = [x + 1e-3 for x in line]
        b = ("b", None, {"fields": {"v": {"coordinate": moved, "exact": [2 * x for x in moved]}}})
        self.assertEqual(render.groups_with_own_exact([a, b], "v"), ["a"])

    def test_axes_name_what_they_hold(self):
        good = self.results["studies"][0]
        self.assertEqual(render.resolution_label(good), "N, the particle count")
        inverted = dict(good, resolution="ccour", resolution_inverted=True)
        self.assertEqual(render.resolution_label(inverted), "1/ccour")
        self.assertEqual(render.resolution_label(dict(good, resolution="K")), "K")
        settling = {"scene": "settling"}
        run = {"summary": {"params": {"smin": "0.1", "smax": "1000", "species": "10"}}}
        self.assertEqual(render.field_label(settling, run, "eps10"), "ε_10 (1 mm)")
        self.assertEqual(render.field_label(settling, run, "eps1"), "ε_1 (0.1 µm)")
        run = {"summary": {"params": {"sizes": "1,3000"}}}
        self.assertEqual(render.field_label(settling, run, "eps2"), "ε_2 (3 mm)")

    def test_errors_are_drawn_relative_to_the_field_s_scale_and_named_so(self):
        wave = {"scene": "dustywave"}
        run = {"summary": {"params": {"amp": "1e-4", "cs": "2", "rhog": "1", "rhod": "0.5,0.25"}}}
        self.assertEqual(render.error_scale(wave, run, "v_g"), (2e-4, "A c_s"))
        self.assertEqual(render.error_scale(wave, run, "rho_d2"), (0.25e-4, "A ρ_d0"))
        self.assertEqual(render.normalised_name(wave, run, "v_g", "L1"), "L1(v_g)/(A c_s)")
        box = {"scene": "dustybox"}
        run = {"summary": {"params": {"vg": "0", "vd": "1,0.5,-1"}}}
        self.assertEqual(render.normalised_name(box, run, "v_d2", "Linf"), "Linf(v_d2)/Δv_0")
        # Dimensionless already: named, not divided.
        settling = {"scene": "settling"}
        run = {"summary": {"params": {"sizes": "1,3000"}}}
        self.assertEqual(render.error_scale(settling, run, "eps1"), (1.0, ""))
        self.assertEqual(render.normalised_name(settling, run, "eps1", "L1"), "L1(ε_1 (1 µm))")
        # The convergence figure's data: the raw error and the scale it was drawn against.
        st = json.loads(json.dumps(self.results["studies"][0]))
        st["scene"] = "soundwave"
        for r in st["runs"]:
            r["summary"]["params"] = {"amp": "1e-2", "cs": "1"}
        _, rows = render.convergence_figure(st)
        self.assertTrue(rows and all(r["scale"] == 1e-2 for r in rows))

    def test_every_markdown_table_row_has_its_header_s_cells(self):
        # A check whose text holds |x| (the settling rows once broke the table so).
        results = json.loads(json.dumps(self.results))
        results["studies"][0]["checks"][1]["description"] = "L1 over |x| < 0.5"
        results["studies"][0]["checks"][1]["reason"] = "within |v| <= 1 % of A"
        lines = self.render_variant(results, "pipes").splitlines()

        def cells(line):  # unescaped '|' separate the cells
            count, escaped = 0, False
            for ch in line:
                count += ch == "|" and not escaped
                escaped = ch == "\\" and not escaped
            return count

        tables, header = 0, None
        for line in lines:
            if not line.startswith("|"):
                header = None
                continue
            if header is None:
                header, tables = cells(line), tables + 1
                continue
            self.assertEqual(cells(line), header, line)
        self.assertGreater(tables, 2)
        self.assertIn("\\|x\\|", "\n".join(lines))

    def test_every_link_of_the_page_has_its_target(self):
        import re
        html = self.read("index.html")
        targets = set(re.findall(r'id="([^"]+)"', html))
        links = set(re.findall(r'href="#([^"]+)"', html))
        self.assertIn("contents", targets)
        self.assertIn("good-study", links)
        self.assertFalse(links - targets, links - targets)
        # The topic the hand-made studies belong to heads their sections.
        self.assertIn('id="topic-gas"', html)

    def test_a_3d_column_s_cross_section_draws_every_species(self):
        r = run({"n": "8"}, 100, 1e-3, 1.0)
        r["summary"]["dim"] = 3
        r["summary"]["params"] = {"smin": "0.1", "smax": "1000", "species": "3"}
        r["summary"]["profiles"] = {"coordinate": "z", "t": 2 * 3.141592653589793, "fields": {},
                                    "section": {"y": 0.25, "x": [0.1, 0.2], "z": [-1.0, 1.0],
                                                "rho_d": [[1e-5, 2e-5], [1e-4, 0.0], [3e-3, 1e-3]]}}
        st = study("settling-3d", True, [r], [], [{"name": "n", "values": ["8"]}])
        st["scene"] = "settling"
        png, rows = render.section_figure(st)
        self.assertIsNotNone(png)
        self.assertEqual([(x["species"], x["rho_d"]) for x in rows if x["z"] == 1.0],
                         [(1, 2e-5), (2, 0.0), (3, 1e-3)])
        # No section (a 1D run): no figure.
        self.assertEqual(render.section_figure(self.results["studies"][0]), (None, []))

    def test_known_failures_and_tight_bounds_are_listed_as_deviations(self):
        results = json.loads(json.dumps(self.results))
        results["studies"][0]["checks"][1]["tight_reason"] = "the bound is a peer's number"
        results["studies"][1]["checks"][0]["known_failure"] = "issue 99"
        md = self.render_variant(results, "deviations")
        self.assertIn("2 checks whose bound is not yet the expected physics", md)
        self.assertIn("| [bad-study](#bad-study) | bound check | known failure |", md)
        self.assertIn("(issue 99)", md)
        self.assertIn("within 10 % because: the bound is a peer's number", md)
        # None: no section.
        self.assertNotIn("Known deviations", self.read("report.md"))

    def test_a_failed_render_leaves_the_previous_report_whole(self):
        def figure_bytes():
            folder = os.path.join(self.dir, "figures")
            return {n: open(os.path.join(folder, n), "rb").read() for n in os.listdir(folder)}

        before = {name: self.read(name) for name in ("index.html", "report.md")}
        figures = figure_bytes()
        results = json.loads(json.dumps(self.results))
        for r in results["studies"][0]["runs"]:  # new figures for the first study ...
            r["summary"]["errors"]["v_g"]["L1"] *= 3
        # ... and a study the renderer cannot read, after it.
        results["studies"].append(dict(results["studies"][0], name="late-study", runs=None))
        path = os.path.join(self.dir, "broken.json")
        with open(path, "w") as f:
            json.dump(results, f)
        with self.assertRaises(Exception):
            render.render(path, self.dir)
        self.assertEqual({name: self.read(name) for name in before}, before)
        self.assertEqual(figure_bytes(), figures)
        self.assertFalse([f for f in os.listdir(self.dir) if f.startswith(".render-")])

    def test_the_observed_order_at_every_refinement(self):
        _, rows = render.convergence_figure(self.results["studies"][0])
        rates = {(r["group"], r["from"], r["to"]): r["rate"] for r in render.refinement_rates(rows)}
        # method a: error 1/n^2, method b: 1/n, at n = 25, 50, 100.
        self.assertAlmostEqual(rates[("method=a", 25, 50)], 2.0)
        self.assertAlmostEqual(rates[("method=a", 50, 100)], 2.0)
        self.assertAlmostEqual(rates[("method=b", 50, 100)], 1.0)
        self.assertEqual(len(rates), 4)
        self.assertIn("| method=a | L1(v_g) | 50 → 100 |", self.read("report.md"))

    def test_settling_fronts_against_grain_size_and_spacings_fallen(self):
        r = run({}, 400, 1e-3, 1.0)
        r["summary"].update({"params": {"smin": "1", "smax": "100", "species": "3"},
                             "front_rel_error": [0.05, 0.004, -0.001],
                             "front_resolved": [0, 1, 1],
                             "front_error_spacings": [0.5, 0.1, -0.02],
                             "front_fallen_spacings": [1.0, 25.0, 120.0]})
        st = study("settling-1d", True, [r], [], [])
        st["scene"], st["resolution"] = "settling", ""
        png, rows = render.fronts_figure(st)
        self.assertIsNotNone(png)
        # The unresolved front (1 um) is left out; sizes 10 and 100 um, errors in per cent.
        self.assertEqual([(round(x["size_um"]), x["front_rel_error_percent"]) for x in rows],
                         [(10, 0.4), (100, -0.1)])
        self.assertEqual(render.fronts_figure(self.results["studies"][0]), (None, []))

    def test_a_uniform_box_is_drawn_as_its_relaxation_in_time(self):
        r = run({}, 24, 1e-4, 1.0)
        r["summary"]["outputs"] = [{"t": t, "dv_mean": [0.5 + t, 2.0], "dv_exact": [0.5, 2.0 - t]}
                                   for t in (0.5, 1.0)]
        st = study("dustybox-phantom", True, [r], [], [])
        st["scene"], st["resolution"], st["profile_fields"] = "dustybox", "", []
        png, rows = render.relaxation_figure(st)
        self.assertIsNotNone(png)
        self.assertEqual([(x["phase"], x["t"], x["dv_mean"], x["dv_exact"]) for x in rows],
                         [(1, 0.5, 1.0, 0.5), (1, 1.0, 1.5, 0.5), (2, 0.5, 2.0, 1.5),
                          (2, 1.0, 2.0, 1.0)])
        # A run without outputs has no such figure.
        self.assertEqual(render.relaxation_figure(self.results["studies"][0]), (None, []))

    def test_fig_3_draws_each_species_dust_density_against_the_reference(self):
        z = [-1.0, 0.0, 1.0]
        fields = {"rho": {"coordinate": z, "simulated": [0.5, 1.0, 0.5], "exact": [0.5, 2.0, 0.5]},
                  "eps1": {"coordinate": z, "simulated": [0.1, 0.1, 0.1], "exact": [0.1, 0.2, 0.1]},
                  "eps2": {"coordinate": z, "simulated": [0.0, 0.3, 0.0], "exact": [0.0, 0.3, 0.0]}}
        r = run({}, 3, 1e-3, 1.0)
        r["summary"]["params"] = {"sizes": "1,3000"}
        r["summary"]["profiles"] = {"coordinate": "z", "t": 1.0, "fields": fields}
        st = study("settling-1d", True, [r], [], [])
        st["scene"], st["resolution"] = "settling", ""
        png, rows = render.dust_density_figure(st)
        self.assertIsNotNone(png)
        # rho_d,j = eps_j rho, simulated and reference, labelled by grain size.
        mid = [(x["size"], x["rho_d"], x["rho_d_reference"]) for x in rows if x["z"] == 0.0]
        self.assertEqual(mid, [("ρ_d,1 (1 µm)", 0.1, 0.4), ("ρ_d,2 (3 mm)", 0.3, 0.6)])
        # Not a settling study, or no mixture density: no such figure.
        self.assertEqual(render.dust_density_figure(self.results["studies"][0]), (None, []))
        del fields["rho"]
        self.assertEqual(render.dust_density_figure(st), (None, []))

    def test_cost_against_species_count_with_the_economy_of_one_run(self):
        runs = []
        for method, per_species, fixed in (("onefluid", 0.01, 0.1), ("twofluid", 0.1, 0.0)):
            for n in (1, 2, 10):
                r = run({"method": method, "species": str(n)}, 100, 1e-3, 9.0)
                r["summary"]["pass_seconds"] = {"dust": fixed + per_species * n, "dust.sub": 5.0}
                runs.append(r)
        axes = [{"name": "method", "values": []}, {"name": "species", "values": []}]
        st = study("cost-species", True, runs, [], axes, timed=True)
        png, rows = render.species_cost_figure(st)
        self.assertIsNotNone(png)
        got = {(r["method"], r["species"]): r for r in rows}
        # The passes' seconds ("dust.sub" is part of "dust"), not the wall time.
        self.assertAlmostEqual(got[("onefluid", 10)]["solver_seconds"], 0.2)
        # Ten single-species runs cost 10 x 0.11 s against 0.2 s: 5.5x.
        self.assertAlmostEqual(got[("onefluid", 10)]["economy"], 5.5)
        self.assertAlmostEqual(got[("twofluid", 10)]["economy"], 1.0)
        self.assertAlmostEqual(got[("twofluid", 10)]["over_onefluid"], 5.0)
        self.assertEqual(render.topic_of(st), "performance")
        # Untimed, its times shared the machine: no figure.
        self.assertEqual(render.species_cost_figure(dict(st, timed=False)), (None, []))

    def test_the_paper_s_figures_stand_beside_their_text_with_our_numbers(self):
        self.assertEqual(render.paper_figure_rows(self.results), [])
        runs = []
        for rec, err, over in (("off", 0.031, 0.012), ("linear", 0.014, 0.13), ("mc", 0.013, 0.069)):
            r = run({"reconstruct": rec}, 100, err, 1.0)
            r["summary"]["shock_overshoot"] = [over, over]
            runs.append(r)
        st = study("dustyshock-twofluid", True, runs, [], [{"name": "reconstruct", "values": []}])
        st["resolution"] = ""
        rows = render.paper_figure_rows({"studies": [st]})
        self.assertEqual([r["figure"] for r in rows], ["Fig. 5"])
        self.assertIn("off 3.1 %, 1.2 %, linear 1.4 %, 13 %, mc 1.3 %, 6.9 %", rows[0]["ours"])
        self.assertEqual(rows[0]["command"], st["command"])

    def test_the_first_screen_names_the_mutation_table_s_commit(self):
        results = json.loads(json.dumps(self.results))
        self.assertIn("Mutation tests: not run for this report", self.render_variant(results, "none"))
        results["code"] = {"version": "0.1.0", "commit": "a" * 40, "flags": "-O3"}
        results["mutants"] = {"killed": 2, "total": 2, "commit": "b" * 40, "date": "2026-12-25",
                              "mutants": [{"name": "m", "killed": True, "killed_by": ["s"],
                                           "seconds": 1.0, "how": "x"}] * 2}
        md = self.render_variant(results, "older")
        self.assertIn("Mutants killed **2 of 2** (the mutation tests of commit `bbbbbbbbbbbb`, "
                      "2026-12-25: not this build's commit)", md)
        results["mutants"]["commit"] = "a" * 40
        self.assertNotIn("not this build's commit", self.render_variant(results, "same"))


if __name__ == "__main__":
    unittest.main()
