"""HTML report of a run folder (gearopt.report).

The run folder is synthetic but its numbers are real: designs around the z = 12 and z = 14
rows of Table 15 evaluated with gearmodel.evaluate; z = 13 has only infeasible evaluations and
no selected design.
"""

import os
import re

import numpy as np
import pandas as pd
import pytest

from gearmodel.evaluation import evaluate
from gearopt.report import FIGURE_IDS, build_report

TABLE15 = {  # x, ha, hb, alpha_d [deg], alpha_c [deg], rho_d, rho_c (E14 applies to z = 16, 18)
    12: [-0.2117, 1.3617, 1.5147, 26.115, 22.411, 0.0798, 0.0699],
    14: [-0.0998, 1.5040, 1.6180, 20.933, 17.992, 0.3262, 0.2770],
}
COLS = ["x", "ha", "hb", "alpha_d_deg", "alpha_c_deg", "rho_d", "rho_c"]
PLOTLY_HEADER = re.compile(r"\* plotly\.js v\d")


def _frame(z, X, stage, generation):
    e = evaluate(z, X)
    df = pd.DataFrame(X, columns=COLS)
    df["alpha_d_deg"] = np.degrees(X[:, 3])
    df["alpha_c_deg"] = np.degrees(X[:, 4])
    df.insert(0, "generation", generation)
    df.insert(0, "stage", stage)
    df.insert(0, "teeth", z)
    df["of1"], df["of2"], df["cv"], df["feasible"] = e.of1, e.of2, e.cv, e.feasible
    return df, e


def _front(df):
    f = df[df["feasible"]].sort_values(["of1", "of2"])
    keep, best = [], np.inf
    for i, v in zip(f.index, f["of2"]):
        if v < best:
            keep.append(i)
            best = v
    return f.loc[keep]


def make_run(folder, with_selected=True):
    rng = np.random.default_rng(7)
    scale = np.array([0.03, 0.03, 0.03, np.radians(0.5), np.radians(0.5), 0.02, 0.02])
    evals, fronts, selected = [], [], []
    for z, row in TABLE15.items():
        base = np.array(row, dtype=float)
        base[3:5] = np.radians(base[3:5])
        X = base + rng.normal(size=(300, 7)) * scale
        df, _ = _frame(z, X, "sobol", -1)
        evals.append(df)
        g, _ = _frame(z, base + rng.normal(size=(60, 7)) * scale / 3, "nsga2", 0)
        evals.append(g)
        front = _front(pd.concat([df, g]))
        assert len(front) >= 1
        fronts.append(front.assign(front="teeth"))
        if with_selected:
            s, e = _frame(z, base[None, :], "nsga2", 1)
            s["contact_ratio"], s["tip_width"] = e.contact_ratio, e.tip_width
            s["backlash_check"] = e.backlash_check
            s["active_constraints"] = "eq299;eq298"
            s["mcdm_method"], s["extreme"] = "linear", False
            selected.append(s)
    # z = 13: evaluated, nothing feasible (too large an addendum: pointed teeth)
    bad = np.tile(np.array([0.0, 2.5, 1.6, np.radians(20), np.radians(18), 0.2, 0.2]), (20, 1))
    df13, _ = _frame(13, bad, "sobol", -1)
    assert not df13["feasible"].any()
    evals.append(df13)

    ev = pd.concat(evals, ignore_index=True)
    ev["teeth"] = ev["teeth"].astype(int)
    ev["generation"] = ev["generation"].astype(int)
    ev["feasible"] = ev["feasible"].astype(bool)
    ev.to_parquet(folder / "evaluations.parquet")
    fr = pd.concat(fronts, ignore_index=True)
    glob = _front(fr.assign(feasible=True)).assign(front="global")
    pareto = pd.concat([fr, glob], ignore_index=True)
    pareto[["front", "teeth", "of1", "of2"] + COLS].to_csv(folder / "pareto.csv", index=False)
    sel_cols = ["teeth"] + COLS + ["of1", "of2", "contact_ratio", "tip_width", "backlash_check",
                                   "active_constraints", "mcdm_method", "extreme"]
    sel = pd.concat(selected, ignore_index=True)[sel_cols] if selected else pd.DataFrame(columns=sel_cols)
    sel.to_csv(folder / "selected.csv", index=False)
    (folder / "campaign.yaml").write_text("name: synthetic-table15\nteeth: [12, 13, 14]\n")
    return folder


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    return make_run(tmp_path_factory.mktemp("run"))


def _leftovers(folder):
    return [p.name for p in folder.iterdir() if p.name.endswith(".tmp") or p.name.startswith(".report")]


def test_report_is_self_contained_with_one_div_per_figure(run_dir):
    path = build_report(run_dir)
    assert path == run_dir / "report.html" and path.exists()
    text = path.read_text(encoding="utf-8")
    assert len(PLOTLY_HEADER.findall(text)) == 1           # plotly.js inline, exactly once
    assert text.count("window.PlotlyConfig") == 1
    assert "<script src=" not in text and "<link" not in text     # nothing fetched
    assert text.count('class="plotly-graph-div"') == len(FIGURE_IDS)
    for div_id in FIGURE_IDS:
        assert text.count(f'id="{div_id}"') == 1
    assert "synthetic-table15" in text
    assert "<title>" in text and "(e) Kinematic flow" in text
    assert "z = 13: no feasible design was found." in text
    assert "could not be built" not in text and "could not be drawn" not in text
    assert _leftovers(run_dir) == []


def test_second_build_replaces_report_atomically(run_dir, monkeypatch):
    first = build_report(run_dir)
    inode = os.stat(first).st_ino
    replaced = []
    real_replace = os.replace

    def spy(src, dst):
        replaced.append((os.path.dirname(os.fspath(src)), os.fspath(dst)))
        real_replace(src, dst)

    monkeypatch.setattr(os, "replace", spy)
    second = build_report(run_dir)
    assert second == first and second.exists()
    assert replaced == [(os.fspath(run_dir), os.fspath(first))]   # temp file beside the report
    assert os.stat(second).st_ino != inode                          # a new file, not rewritten
    assert len(PLOTLY_HEADER.findall(second.read_text(encoding="utf-8"))) == 1
    assert _leftovers(run_dir) == []


def test_failed_build_keeps_previous_report(run_dir, monkeypatch):
    good = build_report(run_dir).read_bytes()

    def boom(*args, **kwargs):
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", boom)
    with pytest.raises(OSError):
        build_report(run_dir)
    assert (run_dir / "report.html").read_bytes() == good
    assert _leftovers(run_dir) == []


def test_missing_pieces_do_not_crash(tmp_path):
    folder = make_run(tmp_path, with_selected=False)
    (folder / "pareto.csv").unlink()
    text = build_report(folder).read_text(encoding="utf-8")
    assert "pareto.csv is missing." in text
    assert "could not be built" not in text
    assert "No selected design" in text
    assert len(PLOTLY_HEADER.findall(text)) == 1
    # the Sobol cloud still renders (no front), the others are replaced by messages
    assert text.count('class="plotly-graph-div"') == 1
    for z in (12, 13, 14):
        assert f"z = {z}: no" in text


def test_empty_folder_still_writes_a_page(tmp_path):
    text = build_report(tmp_path).read_text(encoding="utf-8")
    assert "campaign.yaml is missing." in text and "evaluations.parquet is missing." in text
    assert 'class="plotly-graph-div"' not in text
