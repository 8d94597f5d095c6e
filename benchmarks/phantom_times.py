#!/usr/bin/env python3
"""Reads the times in a Phantom log, in every format Phantom prints them, as seconds.

The one place where our scripts read Phantom's timings (phantom_settling.sh and
phantom_dustywave.sh call it; test_phantom_times.py tests it against recorded and constructed
log lines in testdata/phantom_log_lines.txt). Phantom (checked at commit f68ddd7) writes:

  the total at the end of a run ("Total wall time:"; also ">> WALL TIME ="), by its print_time:
      Total wall time:  24.62 s
      Total wall time:  6 min,  32.50 s (=  3.9250E+02s)
      Total wall time:   1 hr,  2 min,   5.50 s (=  3.7255E+03s)
    the number in "(= ...s)" is the whole time in seconds and is taken when present (the hour
    field overflows to *** past 999 h; the seconds field is rounded on its own);
  the timer table at each full dump (since the previous one), wall then cpu, in s below a 120 s
  step, in min up to 7200 s, in h above, so the same row changes unit with the run's length:
       ├─step             :    61.12s     121.44s      1.99   100.00%    99.59%
       ├─step             :   2.10min     3.64min      1.74   100.00%    99.90%
       ├─step             :     2.50h       4.86h      1.94   100.00%    99.89%
  the step counts and times since the previous dump (seconds, as 61, 7.2 or 1.26E+04):
       Since last dump : 132 timesteps, wall: 61s cpu: 121s cpu/wall: 2.0
    ("Since code start" is not read: at this commit it adds the time since the start again at
    every dump, so it reads about twice the run);
  the summary box: "|** Wall time since last summary:   2.096 minutes   **|" (seconds, minutes
    or hours).

  phantom_times.py seconds < LINES        each line's (wall) time in seconds, one per line
  phantom_times.py summary LOG            the run's totals as JSON (below)
  phantom_times.py get LOG FIELD          one of them, for a shell script

Summary fields: total_wall_s (the last "Total wall time"), steps (the "Since last dump" counts
summed over the dumps), step_wall_s and step_cpu_s (the table's top-level "step" row summed
over the dumps: the time in steps, without start-up, dumps and the .ev file, as our
wall_seconds), dump_wall_s (the "Since last dump" walls summed), npart, and timers (every row's
wall time, summed, by its path in the tree: "step/force/local").
"""
import json
import re
import sys

UNITS = {"s": 1.0, "sec": 1.0, "seconds": 1.0, "min": 60.0, "minutes": 60.0, "h": 3600.0,
         "hr": 3600.0, "hours": 3600.0}
NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[EeDd][-+]?\d+)?"

# print_time: optional "H hr," and "M min," fields, then "S.SS s", then "(=  N.NNNNE+NNs)".
PRINT_TIME = re.compile(
    r"(?:(?P<h>\d+|\*+)\s*hr,\s*)?(?:(?P<m>\d+|\*+)\s*min,\s*)?(?P<s>" + NUMBER + r"|\*+)\s*s"
    r"(?:\s*\(=\s*(?P<total>" + NUMBER + r")\s*s\))?\s*$")
PRINT_TIME_LABELS = re.compile(r"(Total wall time:|>> WALL TIME =)")
# A timer row: tree label, colon, wall and cpu each with its unit glued on.
TIMER_ROW = re.compile(
    r"^\s*(?P<tree>(?:[│|]\s*)*)[├└]─(?P<name>\S+)\s*:\s*(?P<wall>" + NUMBER + r")(?P<wu>min|s|h)"
    r"\s+(?P<cpu>" + NUMBER + r")(?P<cu>min|s|h)\s")
SINCE_DUMP = re.compile(
    r"Since last dump\s*:\s*(?P<steps>\d+)\s+timesteps,\s*wall:\s*(?P<wall>" + NUMBER + r")s"
    r"\s+cpu:\s*(?P<cpu>" + NUMBER + r")s")
SUMMARY_BOX = re.compile(r"Wall time since last summary:\s*(?P<value>" + NUMBER +
                         r")\s*(?P<unit>seconds|minutes|hours)")
NPART = re.compile(r"npart total\s*=\s*(?P<n>\d+)")
NP_STEP = re.compile(r"\bnp\s*=\s*(?P<n>\d+)")


def number(text):
    return float(text.replace("D", "E").replace("d", "e"))


def print_time_seconds(text):
    """Seconds of print_time's output (the part after its label)."""
    m = PRINT_TIME.search(text)
    if not m:
        raise ValueError(f"not a Phantom print_time value: {text.strip()!r}")
    if m.group("total"):
        return number(m.group("total"))
    fields = [m.group("h"), m.group("m"), m.group("s")]
    if any(f and f.startswith("*") for f in fields):
        raise ValueError(f"overflowed field and no total in seconds: {text.strip()!r}")
    h, mins, s = (number(f) if f else 0.0 for f in fields)
    return 3600.0 * h + 60.0 * mins + s


def timer_row(line):
    """(depth, name, wall seconds, cpu seconds) of a timer-table row, or None."""
    m = TIMER_ROW.match(line)
    if not m:
        return None
    depth = m.group("tree").count("│") + m.group("tree").count("|")
    return (depth, m.group("name"), number(m.group("wall")) * UNITS[m.group("wu")],
            number(m.group("cpu")) * UNITS[m.group("cu")])


def line_seconds(line):
    """The (wall) time of one log line in seconds, whichever of Phantom's formats it is in."""
    label = PRINT_TIME_LABELS.search(line)
    if label:
        return print_time_seconds(line[label.end():])
    row = timer_row(line)
    if row:
        return row[2]
    m = SINCE_DUMP.search(line)
    if m:
        return number(m.group("wall"))
    m = SUMMARY_BOX.search(line)
    if m:
        return number(m.group("value")) * UNITS[m.group("unit")]
    raise ValueError(f"no Phantom time in: {line.rstrip()!r}")


def summary(lines):
    out = {"total_wall_s": None, "steps": 0, "step_wall_s": None, "step_cpu_s": None,
           "dump_wall_s": 0.0, "npart": None, "timers": {}}
    path = []
    for line in lines:
        label = PRINT_TIME_LABELS.search(line)
        if label and label.group(1).startswith("Total"):
            out["total_wall_s"] = print_time_seconds(line[label.end():])
            continue
        m = SINCE_DUMP.search(line)
        if m:
            out["steps"] += int(m.group("steps"))
            out["dump_wall_s"] += number(m.group("wall"))
            continue
        row = timer_row(line)
        if row:
            depth, name, wall, cpu = row
            del path[depth:]
            path.append(name)
            key = "/".join(path)
            out["timers"][key] = out["timers"].get(key, 0.0) + wall
            if depth == 0 and name == "step":
                out["step_wall_s"] = (out["step_wall_s"] or 0.0) + wall
                out["step_cpu_s"] = (out["step_cpu_s"] or 0.0) + cpu
            continue
        if out["npart"] is None:
            m = NPART.search(line) or (NP_STEP.search(line) if line.lstrip().startswith("t =")
                                       else None)
            if m:
                out["npart"] = int(m.group("n"))
    return out


def main(argv):
    if len(argv) >= 2 and argv[1] == "seconds":
        status = 0
        for line in sys.stdin:
            if not line.strip():
                continue
            try:
                print(repr(line_seconds(line)))
            except ValueError as e:
                print(f"phantom_times: {e}", file=sys.stderr)
                status = 2
        return status
    if len(argv) in (3, 4) and argv[1] in ("summary", "get"):
        with open(argv[2], encoding="utf-8", errors="replace") as f:
            s = summary(f)
        if argv[1] == "summary":
            print(json.dumps(s, indent=2))
            return 0
        if len(argv) != 4 or argv[3] not in s or isinstance(s[argv[3]], dict):
            print(f"phantom_times: get LOG FIELD, FIELD one of "
                  f"{', '.join(k for k in s if k != 'timers')}", file=sys.stderr)
            return 2
        if s[argv[3]] is None or (argv[3] == "steps" and s["steps"] == 0):
            print(f"phantom_times: {argv[2]} has no {argv[3]} (did the run finish?)",
                  file=sys.stderr)
            return 1
        print(s[argv[3]])
        return 0
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
