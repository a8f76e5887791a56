"""The HTML reports as a user sees them: every figure draws in a real browser, no console
error (headless Chromium)."""

from __future__ import annotations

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


def test_campaign_report_draws_and_looks_like_a_report(tmp_path, gearopt_cli, chromium, repo_root):
    from PIL import Image

    code, _, err = gearopt_cli("run", repo_root / "campaigns" / "quickstart.yaml",
                               "--out", tmp_path, "--quiet")
    assert code == 0, err
    (run_dir,) = [p for p in tmp_path.iterdir() if p.is_dir()]
    check_page(chromium, run_dir / "report.html")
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
