"""multigrain from Python: the exact solutions of its analytic library on NumPy arrays, its
snapshot readers, `check` (the same dict as `multigrain check --json`), and the study
registry and results for notebooks.

    import multigrain
    multigrain.analytic.dustywave(x=[0, 0.25], t=1, K=1000)   # dict of arrays by column
    snap = multigrain.read_snapshot("dump_00001")            # Phantom, HDF5, ours, CSV
    multigrain.check("dustywave", "dump_00001", K=1000)["errors"]["v_g"]["L1"]

Parameters take the command line's names and defaults (a dash becomes an underscore:
dust_flux for --dust-flux); lists may be given as sequences. A wrong argument raises
ValueError naming the parameter and its allowed range.
"""
import json as _json
import types as _types

import numpy as _np

from . import _multigrain

__all__ = ["analytic", "read_snapshot", "check", "studies", "load_results", "problems"]


def _text(name, value):
    """A keyword value as the command line's text (numbers at full precision)."""
    if isinstance(value, str):
        return value
    if isinstance(value, bool):
        raise ValueError(f"parameter {name}: {value!r} is a bool; give a number or a choice")
    if isinstance(value, (int, _np.integer)):
        return str(int(value))
    if isinstance(value, (float, _np.floating)):
        return repr(float(value))
    try:
        items = list(value)
    except TypeError:
        raise ValueError(f"parameter {name}: {value!r} is neither a number, a string nor a list")
    return ",".join(_text(name, v) for v in items)


def _params(names, kwargs, where):
    """Keyword arguments as the command line's {name: text}, refusing names not in `names`."""
    known = {n.replace("-", "_"): n for n in names}
    out = {}
    for key, value in kwargs.items():
        if key not in known:
            raise ValueError(f"{where}: unknown parameter '{key}' (known: {', '.join(sorted(known))})")
        out[known[key]] = _text(key, value)
    return out


def problems():
    """The analytic problems: name, summary, default t and x, and each parameter's spec."""
    return _multigrain.problems()


def _make_problem(info):
    name = info["name"]

    def evaluate(x=None, t=None, **params):
        xs = _np.asarray(_positions(info["default_x"]) if x is None else x, dtype=float)
        if xs.ndim == 0:
            xs = xs.reshape(1)
        if xs.ndim != 1:
            raise ValueError(f"x: a one-dimensional array of positions, not {xs.ndim}-dimensional")
        times = _multigrain.number_list(info["default_t"], "--t") if t is None else t
        if _np.ndim(times) == 0:
            times = [times]
        for tt in times:
            if not isinstance(tt, (int, float, _np.integer, _np.floating)) or isinstance(tt, bool):
                raise ValueError(f"t: {tt!r} is not a number")
        given = _params([s["name"] for s in info["params"]], params, name)
        blocks = [_multigrain.evaluate(name, given, float(tt), xs) for tt in times]
        if len(blocks) == 1:
            return blocks[0]
        # Several times: as the command prints them, a leading t column, blocks in time order.
        out = {"t": _np.concatenate([_np.full(xs.size, float(tt)) for tt in times])}
        for column in blocks[0]:
            out[column] = _np.concatenate([b[column] for b in blocks])
        return out

    lines = [f"{info['summary']}", "", "Parameters (keywords, defaults as the command line's):"]
    for s in info["params"]:
        lines.append(f"  {s['name'].replace('-', '_')}: {s['help']} [default {s['default'] or '-'}; "
                     f"allowed {s['range']}]")
    evaluate.__name__ = name.replace("-", "_")
    evaluate.__doc__ = "\n".join(lines)
    return evaluate


def _positions(text):
    """A default --x (a comma list, or start:stop:count), expanded as the command line does."""
    return _multigrain.number_list(text, "--x")


analytic = _types.SimpleNamespace(
    **{p["name"].replace("-", "_"): _make_problem(p) for p in _multigrain.problems()})
analytic.__doc__ = "Every exact and reference solution of `multigrain analytic`, as functions."


def read_snapshot(path, format="auto"):
    """A snapshot (Phantom native or HDF5, multigrain HDF5, CSV) as a dict of NumPy arrays:
    x0.., v0.., m, h, rho, u (adiabatic), eps (one array per one-fluid species), dust_phases
    (two-fluid), with t, dim, format, header (Phantom's tags, its units udist, umass, utime
    among them), params and notes. Lengths and times are in the file's own units."""
    snap = _multigrain.read_snapshot(str(path), format)
    header = snap["header"]
    snap["units"] = {k: header[k][0] for k in ("udist", "umass", "utime") if k in header} or \
        {"system": "code units of the file"}
    return snap


def check(problem, path, format="auto", **params):
    """`multigrain check PROBLEM PATH` for one file: the same dict as one entry of its JSON's
    "snapshots" (errors by field and norm, params and where each came from, totals)."""
    given = _params(_multigrain.scene_params(problem), params, f"check {problem}")
    return _json.loads(_multigrain.check(problem, given, str(path), format))


def studies(set=None):
    """The study registry: each study's name, scene, summary, set, parameters, axes and checks
    (with their reasons); `set` keeps one set ("quick" or "full")."""
    return [s for s in _multigrain.studies() if set is None or s["set"] == set]


def load_results(path):
    """A results.json of `multigrain verify`/`report`, as a dict."""
    with open(path) as f:
        return _json.load(f)
