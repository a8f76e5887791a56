"""The pump campaign report (:func:`gearopt.reports.pump.build_pump_report`) of a tiny pump
campaign run once for the module (about two minutes, hence slow): the answer card first,
a section per stage, the picks' numbers those of ``selected.csv``, the verdicts those of
``requirements.json``, the page of a run whose designs all miss a limit and of a run stopped
after stage 2, and in headless Chromium every figure drawn and no table wider than the page.
"""

from __future__ import annotations

import json
import math
import re
import shutil
from html.parser import HTMLParser

import numpy as np
import pandas as pd
import pytest

from gearopt.reports.pump import PICK_ROWS, SECTION_IDS, build_pump_report
from gearopt.reports.pump_data import STAGES

pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("tiny-pump")]

#: the bulky files a copy of the run folder leaves out (the report reads none of them)
BULK = shutil.ignore_patterns("cache", "*.npz", "*.parquet", "series", "points", "cases",
                              "baseline", "final")


@pytest.fixture(scope="module")
def run_dir(tiny_pump):
    return tiny_pump[1]


@pytest.fixture(scope="module")
def page(run_dir):
    html = build_pump_report(run_dir)
    (run_dir / "report.html").write_text(html, encoding="utf-8")
    return html


class Tables(HTMLParser):
    """The text of every cell of every table with an id: ``{id: [[cell, ...], ...]}``
    (``<br>`` as a newline)."""

    def __init__(self, html):
        super().__init__()
        self.tables, self.current, self.cell = {}, None, None
        self.feed(html)

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "table" and a.get("id"):
            self.current = self.tables.setdefault(a["id"], [])
        elif tag == "tr" and self.current is not None:
            self.current.append([])
        elif tag in ("td", "th") and self.current is not None:
            self.cell = []
        elif tag == "br" and self.cell is not None:
            self.cell.append("\n")

    def handle_endtag(self, tag):
        if tag == "table":
            self.current = None
        elif tag in ("td", "th") and self.cell is not None:
            self.current[-1].append("".join(self.cell).strip())
            self.cell = None

    def handle_data(self, data):
        if self.cell is not None:
            self.cell.append(data)


_SUPER = str.maketrans("⁻⁰¹²³⁴⁵⁶⁷⁸⁹", "-0123456789")


def number(text):
    """The number a table cell shows (thin-space groups, ``1.5×10⁻⁷``)."""
    t = text.replace("\u202f", "").strip()
    if "×10" in t:
        m, e = t.split("×10")
        return float(m) * 10.0 ** int(e.translate(_SUPER))
    return float(t)


def test_the_answer_card_comes_first(page, run_dir, tiny_pump_spec):
    heads = re.findall(r"<h2 id='([^']+)'", page)
    assert heads[0] == "answer"
    first_table = re.search(r"<table[^>]*id='([^']+)'", page).group(1)
    assert first_table == "requirements-table"
    rows = Tables(page).tables["requirements-table"]
    text = "\n".join(r[0] for r in rows)
    for key in tiny_pump_spec["requirements"]["limits"]:
        assert key in text, key
    assert "duty point 1" in text and "duty point 2" in text
    assert "circuit and fluid" in text and "displacement" in text
    assert rows[0][2:] == [f"pick-0 (z = {pd.read_csv(run_dir / 'selected.csv')['teeth'][0]})"]


def test_every_stage_has_a_section_in_order(page):
    ids = re.findall(r"<h[23] id='([^']+)'", page)
    for stage in STAGES:
        assert f"stage-{stage}" in ids, stage
    assert [i for i in ids if i in SECTION_IDS] == list(SECTION_IDS)


def test_the_picks_numbers_are_those_of_selected_csv(page, run_dir, tiny_pump_spec):
    selected = pd.read_csv(run_dir / "selected.csv")
    rows = {r[0]: r[1:] for r in Tables(page).tables["picks-table"]}
    duty = tiny_pump_spec["requirements"]["duty_points"]
    checked = 0
    for col, label, f in PICK_ROWS:
        if col.endswith("@"):
            cases = [(f"{col}{i}", label.format(duty=f"{d['speed_rpm']:g} rpm, "
                                                     f"{d['delta_p_bar']:g} bar"))
                     for i, d in enumerate(duty)]
        else:
            cases = [(col, label)]
        for c, lab in cases:
            if c not in selected.columns or c == "map_ok":
                continue
            for k, v in enumerate(selected[c]):
                shown = rows[lab][k]
                if isinstance(v, (bool,)) or str(v) in ("True", "False"):
                    assert shown == ("yes" if str(v) == "True" else "no"), (c, shown, v)
                elif isinstance(v, str):
                    assert shown == v, (c, shown, v)
                elif isinstance(v, float) and math.isnan(v):
                    assert shown == "–", (c, shown)
                else:
                    assert number(shown) == pytest.approx(f * v, rel=6e-4, abs=1e-12), (c, shown)
                    checked += 1
    assert checked >= 15
    ok, points = selected["map_ok"][0], selected["map_points"][0]
    assert rows["operating map: points simulated / run"][0] == f"{ok} / {points}"


def test_the_verdicts_are_those_of_requirements_json(page, run_dir):
    checks = json.loads((run_dir / "picks" / "pick-0" / "requirements.json").read_text())
    rows = {r[0]: r[2] for r in Tables(page).tables["requirements-table"][1:]}
    for c in checks:
        key = c["requirement"]
        if c.get("limit") is None and "value" in c or key.startswith("displacement"):
            continue
        cell = next((v for k, v in rows.items() if key in k or k.startswith(key)), None)
        assert cell is not None, key
        assert ("not met" not in cell) == c["met"], (key, cell)
        if c.get("by") is not None and key == "min_tip_land_mm":
            by = re.search(r"by ([+−])([0-9.]+)", cell)
            assert float(by.group(2)) * (1 if by.group(1) == "+" else -1) == pytest.approx(
                c["by"], rel=1e-2)


def test_the_picks_link_their_drawings_and_the_stage_table_counts(page, run_dir):
    assert "href='picks/pick-0/gear.dxf'" in page
    assert (run_dir / "picks" / "pick-0" / "gear.dxf").is_file()
    stages = json.loads((run_dir / "stages.json").read_text())
    rows = Tables(page).tables["stage-table"]
    assert [r[0] for r in rows[1:]] == [f"{i} {s}" for i, s in enumerate(STAGES, 1)]
    search = stages["search"]["result"]
    assert f"{search['designs']} designs judged" in rows[4][2]
    assert "rank_correlation_of1_ripple" in page


def test_the_kinematic_and_final_picks_compare_on_the_simulated_score(page, run_dir):
    """Must show 3: each kinematic pick beside the final picks with its MCDM score of the
    simulated objectives, the numbers of the picks stage's result."""
    res = json.loads((run_dir / "stages.json").read_text())["picks"]["result"]
    rows = Tables(page).tables["changed-table"]
    col = rows[0].index("score")
    shown = {r[0].split()[-1].strip("()"): r[col] for r in rows[1:]}
    for key, score in zip(res["kinematic_picks"] + res["picks"],
                          res["score_kinematic_picks"] + res["score_picks"]):
        if score is None:
            continue
        cell = shown[key]
        assert number(cell) == pytest.approx(score, rel=2e-3), (key, cell, score)
    if res["score_picks"] and res["score_kinematic_picks"]:
        assert "score worse than every final pick" in page


def _copy(run_dir, dest):
    shutil.copytree(run_dir, dest, ignore=BULK)
    return dest


def test_a_run_where_no_design_meets_a_limit_says_which_and_by_how_much(run_dir, tmp_path):
    """The files of a run whose every design misses min_volumetric_efficiency (edited copies:
    the report shows what the files hold)."""
    d = _copy(run_dir, tmp_path / "unmet")
    ev = pd.read_csv(d / "evaluations.csv")
    ok = ev["status"] == "ok"
    ev.loc[ok, "margin_volumetric_efficiency"] = 0.05 + 0.01 * np.arange(int(ok.sum()))
    ev.loc[ok, "feasible"] = False
    ev.to_csv(d / "evaluations.csv", index=False)
    sel = pd.read_csv(d / "selected.csv")
    sel["meets_requirements"] = False
    sel["unmet"] = "min_volumetric_efficiency (by -0.035 )"
    sel.to_csv(d / "selected.csv", index=False)
    stages = json.loads((d / "stages.json").read_text())
    stages["picks"]["result"]["meet_requirements"] = False
    (d / "stages.json").write_text(json.dumps(stages))
    html = build_pump_report(d)
    assert "No judged design meets every limit" in html
    assert "pick-0 (z = " in html and "misses: min_volumetric_efficiency (by -0.035 )" in html
    rows = Tables(html).tables["unmet-table"]
    assert rows[1][0] == "min_volumetric_efficiency"
    assert "5 % of the limit" in rows[1][3]
    assert html.index("requirements-table") < html.index("unmet-table") < html.index(
        "id='picks'")


def test_a_run_stopped_after_sizing_still_has_a_page(run_dir, tmp_path):
    d = _copy(run_dir, tmp_path / "stopped")
    for name in ("evaluations.csv", "selected.csv", "front.csv", "meta.json", "rerank.csv",
                 "search.csv"):
        (d / name).unlink(missing_ok=True)
    shutil.rmtree(d / "picks")
    stages = json.loads((d / "stages.json").read_text())
    (d / "stages.json").write_text(json.dumps({k: stages[k] for k in ("kinematic", "sizing")}))
    html = build_pump_report(d)
    assert "The run has no picks yet (stages done: kinematic, sizing)" in html
    assert "Stage 5 has not run." in html and "Stage 4 has not run." in html
    assert "Plotly.newPlot" in html                      # the kinematic fronts still draw
    assert Tables(html).tables["sizing-table"][1][0] in ("12", "13")


#: appended to a copy of the page: the widths the browser laid out, as JSON in the DOM
MEASURE = """<script>
window.addEventListener('load', () => { setTimeout(() => {
  const page = document.documentElement.clientWidth;
  const out = {page: page, scroll: document.documentElement.scrollWidth, tables: []};
  for (const t of document.querySelectorAll('table')) {
    const box = t.closest('.wide') || t;
    out.tables.push({id: t.id, wrapped: box !== t, right: box.getBoundingClientRect().right});
  }
  const pre = document.createElement('pre'); pre.id = 'measured';
  pre.textContent = JSON.stringify(out); document.body.appendChild(pre);
}, 500); });
</script>"""


def test_in_a_browser_every_figure_draws_and_no_table_is_wider_than_the_page(page, run_dir,
                                                                             chromium):
    probe = run_dir / "probe.html"
    probe.write_text(page.replace("</body>", MEASURE + "</body>"), encoding="utf-8")
    dom, console = chromium(probe)
    assert not [m for m in console if "Uncaught" in m or "Error" in m], console
    wanted = set(re.findall(r'Plotly\.newPlot\(\s*"([^"]+)"', page))
    assert len(wanted) >= 5
    drawn = set(re.findall(r'<div[^>]*id="([^"]+)"[^>]*class="[^"]*js-plotly-plot', dom)
                + re.findall(r'<div[^>]*class="[^"]*js-plotly-plot[^"]*"[^>]*id="([^"]+)"', dom))
    assert wanted <= drawn, sorted(wanted - drawn)
    measured = json.loads(re.search(r'<pre id="measured">(.*?)</pre>', dom, re.S).group(1)
                          .replace("&quot;", '"'))
    assert measured["tables"], "no table measured"
    assert measured["scroll"] <= measured["page"], measured
    for t in measured["tables"]:
        assert t["wrapped"], t
        assert t["right"] <= measured["page"] + 0.5, t
