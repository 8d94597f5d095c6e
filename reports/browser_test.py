#!/usr/bin/env python3
"""Headless Chromium opens a rendered report: no script error and every figure decoded with a
non-zero size; and a page with one figure broken on purpose is caught. The report is rendered
from the hand-made results of test_render.py, or given as PAGE (a report's index.html, e.g.
reports/out/index.html: then also its height at 1400 px wide). Exits 0 when both hold, 1
otherwise.

Usage: browser_test.py [CHROMIUM [PAGE]]   (default: chromium on the PATH)"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import test_render  # noqa: E402

# Run after the page has loaded: the figures that did not decode, and any script error, written
# into the page for --dump-dom to print.
PROBE = """<script>
window.__errors = [];
window.addEventListener('error', e => window.__errors.push(String(e.message || e.type)), true);
window.addEventListener('load', () => {
  const imgs = Array.from(document.images);
  const broken = imgs.filter(i => !i.complete || i.naturalWidth === 0 || i.naturalHeight === 0
                                  || i.getBoundingClientRect().width === 0);
  const out = document.createElement('pre');
  out.id = 'browser-probe';
  out.textContent = 'figures=' + imgs.length + ' broken=' + broken.length +
                    ' errors=' + window.__errors.length + ' height=' +
                    document.documentElement.scrollHeight + ' ' + window.__errors.join('|');
  document.body.appendChild(out);
});
</script>"""


def probe(chromium, page):
    """The probe's line for `page` (a path), and Chromium's console errors."""
    with open(page) as f:
        html = f.read()
    probed = page.replace(".html", "-probe.html")
    with open(probed, "w") as f:
        f.write(html.replace("<head>", "<head>\n" + PROBE, 1))
    profile = tempfile.mkdtemp(prefix="chromium-profile-")
    try:
        done = subprocess.run(
            [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
             f"--user-data-dir={profile}", "--enable-logging=stderr", "--v=0",
             "--window-size=1400,1000", "--virtual-time-budget=10000", "--dump-dom",
             "file://" + os.path.abspath(probed)],
            capture_output=True, text=True, timeout=120)
    finally:
        shutil.rmtree(profile, ignore_errors=True)
    line = re.search(r'<pre id="browser-probe">([^<]*)</pre>', done.stdout)
    console = [l for l in done.stderr.splitlines() if "CONSOLE" in l and "ERROR" in l.upper()]
    return (line.group(1) if line else None), console


def main():
    chromium = sys.argv[1] if len(sys.argv) > 1 else shutil.which("chromium")
    if not chromium:
        print("FAIL: no chromium (scripts/setup.sh installs it)")
        return 1
    given = sys.argv[2] if len(sys.argv) > 2 else None
    case = test_render.RenderTest("test_every_file_is_written")
    case.setUp()
    page = os.path.join(case.dir, "index.html")
    if given:  # probed from a copy beside the test's, so the given report is left as it was
        shutil.copyfile(given, page)
    fail = 0
    line, console = probe(chromium, page)
    m = re.match(r"figures=(\d+) broken=(\d+) errors=(\d+)", line or "")
    if not m or int(m.group(1)) == 0 or m.group(2) != "0" or m.group(3) != "0" or console:
        print(f"FAIL: the report in Chromium: {line!r}; console: {console}")
        fail = 1
    else:
        height = re.search(r"height=(\d+)", line)
        print(f"ok: {m.group(1)} figures decoded with a size, no script error"
              + (f"; page height {height.group(1)} px at 1400 px wide" if height else ""))
    # One figure broken on purpose (its PNG data cut short): the probe must see it.
    with open(page) as f:
        html = f.read()
    broken = re.sub(r'src="data:image/png;base64,([A-Za-z0-9+/]{40})[^"]*"',
                    r'src="data:image/png;base64,\1"', html, count=1)
    bad = os.path.join(case.dir, "broken.html")
    with open(bad, "w") as f:
        f.write(broken)
    line, _ = probe(chromium, bad)
    m = re.match(r"figures=(\d+) broken=(\d+)", line or "")
    if not m or m.group(2) != "1":
        print(f"FAIL: a broken figure was not caught: {line!r}")
        fail = 1
    else:
        print("ok: the figure broken on purpose is caught (broken=1)")
    shutil.rmtree(case.dir, ignore_errors=True)
    return fail


if __name__ == "__main__":
    sys.exit(main())
