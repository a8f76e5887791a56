"""The HTML reports as a user sees them: every figure draws in a real browser, no console
error (headless Chromium); the campaign, simulation and ripple reports open with the answer
card and no table is wider than the page."""

from __future__ import annotations

import json
import re

import pytest

pytestmark = pytest.mark.slow

DRAWN = re.compile(r'<div[^>]*class="[^"]*js-plotly-plot[^"]*"[^>]*id="([^"]+)"'
                   r'|<div[^>]*id="([^"]+)"[^>]*class="[^"]*js-plotly-plot')


def drawn_figures(dom):
    """Ids of the plotly divs that plotly has drawn (it adds ``js-plotly-plot`` and an SVG)."""
    return {a or b for a, b in DRAWN.findall(dom)}


def errors(console):
    return [m for m in console if "Uncaught" in m or "Error" in m]


def figure_divs(html):
    """Ids of the divs the page asks plotly to draw into."""
    return set(re.findall(r'Plotly\.newPlot\(\s*"([^"]+)"', html))


def check_page(chromium, page):
    html = page.read_text(encoding="utf-8")
    wanted = figure_divs(html)
    assert wanted, f"{page.name}: no figure"
    dom, console = chromium(page)
    assert not errors(console), console
    assert wanted <= drawn_figures(dom), sorted(wanted - drawn_figures(dom))
    assert dom.count("main-svg") >= len(wanted)


#: measures the laid-out page in the browser (every <details> opened): the tables that stick
#: out of the window (a table in a sideways-scrolling box counts by its box) and the page's
#: own horizontal overflow; writes them as JSON into <pre id="layout-check">
LAYOUT_CHECK = """<script>window.addEventListener('load', function () {
  document.querySelectorAll('details').forEach(function (d) { d.open = true; });
  var w = document.documentElement.clientWidth, bad = [];
  document.querySelectorAll('table').forEach(function (t, i) {
    var box = t, p = t.parentElement;
    while (p && p !== document.body) {
      var o = getComputedStyle(p).overflowX;
      if (o === 'auto' || o === 'scroll' || o === 'hidden') { box = p; break; }
      p = p.parentElement;
    }
    var r = box.getBoundingClientRect();
    if (r.right > w + 1 || r.left < -1) { bad.push(i + ': ' + Math.round(r.left) + '..' + Math.round(r.right)); }
  });
  var out = document.createElement('pre');
  out.id = 'layout-check';
  out.textContent = JSON.stringify({width: w, scroll: document.documentElement.scrollWidth,
                                    tables: document.querySelectorAll('table').length, bad: bad});
  document.body.appendChild(out);
});</script>"""


def check_answer_first_and_tables_fit(chromium, page):
    """The page opens with the answer card (before any figure or other table) and, laid out
    in the browser's window (800 px wide, narrower than the pages' 1250 px), no table and
    nothing else is wider than the page."""
    html = page.read_text(encoding="utf-8")
    probe = page.with_name(page.stem + "-layout.html")
    probe.write_text(html.replace("</body>", LAYOUT_CHECK + "</body>"), encoding="utf-8")
    dom, console = chromium(probe)
    assert not errors(console), console
    card = dom.find("class=\"answer\"")
    assert card >= 0, f"{page.name}: no answer card"
    for first in ("js-plotly-plot", "<table", "plotly-graph-div"):
        at = dom.find(first)
        assert at < 0 or card < at, f"{page.name}: {first} before the answer card"
    assert dom.find("<dd>", card) > card                         # the card holds values
    found = re.search(r'<pre id="layout-check">(.*?)</pre>', dom, re.S)
    assert found, "the layout check did not run"
    layout = json.loads(found.group(1).replace("&amp;", "&"))
    assert layout["tables"] >= 1
    assert layout["bad"] == [], f"{page.name}: tables wider than the page: {layout}"
    assert layout["scroll"] <= layout["width"] + 1, f"{page.name}: the page scrolls sideways {layout}"


def test_geometry_report_draws(tmp_path, gearopt_cli, chromium):
    code, _, err = gearopt_cli("geometry", "ref2-spur", "--steps", 220, "--n-jobs", 1,
                               "--out", tmp_path / "g")
    assert code == 0, err
    check_page(chromium, tmp_path / "g" / "geometry.html")


def test_simulation_report_draws(tmp_path, gearopt_cli, chromium):
    code, _, err = gearopt_cli("simulate", "ref2-spur", "--steps", 110, "--max-revolutions", 2,
                               "--n-jobs", 1, "--out", tmp_path / "s")
    assert code == 0, err
    check_page(chromium, tmp_path / "s" / "report.html")
    check_answer_first_and_tables_fit(chromium, tmp_path / "s" / "report.html")
    html = (tmp_path / "s" / "report.html").read_text(encoding="utf-8")
    # a spur pump: no all-zero axial-force or tilting-moment panel, a sentence instead
    assert "Axial forces on the gears (Figure 137): zero" in html
    assert "Tilting moments from pressure and contact (Figure 152): zero" in html
    assert "<details class='appendix'>" in html


def test_ripple_report_opens_with_the_answer(tmp_path, gearopt_cli, chromium):
    code, _, err = gearopt_cli("ripple", "ref2-spur", "--n-jobs", 1, "--out", tmp_path / "r")
    assert code == 0, err
    page = tmp_path / "r" / "report.html"
    check_page(chromium, page)
    check_answer_first_and_tables_fit(chromium, page)
    html = page.read_text(encoding="utf-8")
    assert "No full simulation in this run" in html          # no --validate: said so
    table = html.split("<h2>Harmonics table</h2>")[1].split("<details")[0]
    assert "e-1" not in table                                # round-off shown as 0


def test_campaign_report_draws_and_looks_like_a_report(tmp_path, gearopt_cli, chromium, repo_root):
    from PIL import Image

    code, _, err = gearopt_cli("run", repo_root / "campaigns" / "quickstart.yaml",
                               "--out", tmp_path, "--quiet")
    assert code == 0, err
    (run_dir,) = [p for p in tmp_path.iterdir() if p.is_dir()]
    check_page(chromium, run_dir / "report.html")
    check_answer_first_and_tables_fit(chromium, run_dir / "report.html")
    shot = tmp_path / "report.png"
    chromium(run_dir / "report.html", screenshot=shot)
    img = Image.open(shot).convert("RGB")
    assert img.size == (1400, 2400)
    # a drawn page: many colours (fronts, gear drawings), not a blank or an error page
    colours = img.getcolors(maxcolors=1 << 20)
    assert colours is not None and len(colours) > 200
    white = max(c for c, rgb in colours if rgb == (255, 255, 255)) if any(
        rgb == (255, 255, 255) for _, rgb in colours) else 0
    assert white < 0.97 * img.size[0] * img.size[1]
