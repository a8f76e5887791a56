"""HTML report of a run folder (gearopt.reports).

The run folder is synthetic but its numbers are real: designs around the z = 12 and z = 14
rows of Table 15 evaluated with gearmodel.evaluate; z = 13 has only infeasible evaluations and
no selected design. The NSGA-II stage is two "islands" of five generations of perturbed
designs; convergence.csv holds the normalised hypervolume of their feasible non-dominated sets
and pareto.csv the constraints active (margin within ACTIVE_TOL of its bound) on each front
design.
"""

import os
import re

import numpy as np
import pandas as pd
import pytest

from gearmodel.design.constraints import DESCRIPTIONS
from gearmodel.design.evaluation import evaluate
from gearopt.reports.campaign import FIGURE_IDS, build_report
from gearopt.reports.campaign_fronts import active_fractions, mcdm_sweep
from gearopt.search.mcdm import METHODS, select
from gearopt.services.curves import write_curves

TABLE15 = {  # x, ha, hb, alpha_d [deg], alpha_c [deg], rho_d, rho_c (E14 applies to z = 16, 18)
    12: [-0.2117, 1.3617, 1.5147, 26.115, 22.411, 0.0798, 0.0699],
    14: [-0.0998, 1.5040, 1.6180, 20.933, 17.992, 0.3262, 0.2770],
}
COLS = ["x", "ha", "hb", "alpha_d_deg", "alpha_c_deg", "rho_d", "rho_c"]
PLOTLY_HEADER = re.compile(r"\* plotly\.js v\d")
#: margin within which a constraint counts as active. The runner uses 1e-3 at converged
#: optima; these perturbed designs are not converged, so a looser band gives a mix.
ACTIVE_TOL = 0.01
ISLANDS, GENERATIONS = 2, 5


def _frame(z, X, stage, generation):
    e = evaluate(z, X)
    df = pd.DataFrame(X, columns=COLS)
    df["alpha_d_deg"] = np.degrees(X[:, 3])
    df["alpha_c_deg"] = np.degrees(X[:, 4])
    df.insert(0, "generation", generation)
    df.insert(0, "stage", stage)
    df.insert(0, "teeth", z)
    df["of1"], df["of2"], df["cv"], df["feasible"] = e.of1, e.of2, e.cv, e.feasible
    df["tip_width"] = e.tip_width
    names = e.constraint_names
    tol = [1e-5 if n.startswith("eq302") else ACTIVE_TOL for n in names]   # 0.1 eps, as the runner
    df["active_constraints"] = [";".join(n for n, g, t in zip(names, row, tol) if g > -t)
                                for row in e.G]
    return df, e


def _hv(F, ref):
    """Hypervolume of the 2-D points ``F / ref`` below (1, 1)."""
    P = np.asarray(F, dtype=float) / ref
    P = P[np.all(P < 1.0, axis=1)]
    if len(P) == 0:
        return 0.0
    P = P[np.argsort(P[:, 0])]
    hv, best = 0.0, 1.0
    for f1, f2 in P:
        if f2 < best:
            hv += (1.0 - f1) * (best - f2)
            best = f2
    return hv


def _convergence(z, sobol, gens):
    """Rows of convergence.csv for one problem; ``gens[k][g]`` island k, generation g."""
    ok = sobol[sobol["feasible"]]
    ref = 1.1 * ok[["of1", "of2"]].max().to_numpy()
    rows = []
    for g in range(GENERATIONS):
        pools = []
        for k in range(ISLANDS):
            seen = pd.concat([ok] + [d[d["feasible"]] for d in gens[k][:g + 1]])
            pools.append(seen)
            front = _front(seen)
            rows.append((z, 0.0, k, g, _hv(front[["of1", "of2"]], ref), len(front)))
        front = _front(pd.concat(pools))
        rows.append((z, 0.0, -1, g, _hv(front[["of1", "of2"]], ref), len(front)))
    return rows


def _front(df):
    f = df[df["feasible"]].reset_index(drop=True).sort_values(["of1", "of2"])
    keep, best = [], np.inf
    for i, v in zip(f.index, f["of2"]):
        if v < best:
            keep.append(i)
            best = v
    return f.loc[keep]


def make_run(folder, with_selected=True, with_convergence=True):
    rng = np.random.default_rng(7)
    scale = np.array([0.03, 0.03, 0.03, np.radians(0.5), np.radians(0.5), 0.02, 0.02])
    evals, fronts, selected, conv = [], [], [], []
    for z, row in TABLE15.items():
        base = np.array(row, dtype=float)
        base[3:5] = np.radians(base[3:5])
        X = base + rng.normal(size=(300, 7)) * scale
        df, _ = _frame(z, X, "sobol", -1)
        evals.append(df)
        gens = [[_frame(z, base + rng.normal(size=(15, 7)) * scale / (2 + g), "nsga2", g)[0]
                 .assign(island=k) for g in range(GENERATIONS)] for k in range(ISLANDS)]
        # random perturbations of a Table 15 optimum give one-design fronts; sweeping a
        # pressure angle alone traces a real trade-off (island 1, last generation)
        seen = _front(pd.concat([df] + [d for k in gens for d in k]))
        best = seen[COLS].to_numpy(dtype=float)[0]
        best[3:5] = np.radians(best[3:5])
        sweep = np.tile(best, (82, 1))
        sweep[:41, 3] += np.radians(np.linspace(-0.5, 0.5, 41))
        sweep[41:, 4] += np.radians(np.linspace(-0.5, 0.5, 41))
        gens[1][-1] = pd.concat([gens[1][-1], _frame(z, sweep, "nsga2", GENERATIONS - 1)[0]
                                 .assign(island=1)], ignore_index=True)
        evals += [d for k in gens for d in k]
        conv += _convergence(z, df, gens)
        front = _front(pd.concat([df] + [d for k in gens for d in k]))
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
    pareto[["front", "teeth", "of1", "of2"] + COLS + ["active_constraints"]].to_csv(
        folder / "pareto.csv", index=False)
    if with_convergence:
        pd.DataFrame(conv, columns=["teeth", "tip_width_min", "island", "generation", "hv",
                                    "front_size"]).to_csv(folder / "convergence.csv", index=False)
    sel_cols = ["teeth"] + COLS + ["of1", "of2", "contact_ratio", "tip_width", "backlash_check",
                                   "active_constraints", "mcdm_method", "extreme"]
    sel = pd.concat(selected, ignore_index=True)[sel_cols] if selected else pd.DataFrame(columns=sel_cols)
    sel.to_csv(folder / "selected.csv", index=False)
    write_curves(folder)                    # what the runner writes after selection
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
    # the Sobol cloud and the convergence still render (no front), the others are replaced
    # by messages
    assert text.count('class="plotly-graph-div"') == 2
    assert 'id="fig-cloud"' in text and 'id="fig-convergence"' in text
    for z in (12, 13, 14):
        assert f"z = {z}: no" in text


def test_empty_folder_still_writes_a_page(tmp_path):
    text = build_report(tmp_path).read_text(encoding="utf-8")
    assert "campaign.yaml is missing." in text and "evaluations.parquet is missing." in text
    assert 'class="plotly-graph-div"' not in text


# --------------------------------------------------------------------------------------
# sections (f)-(i)


def _embedded(text, div_id):
    """The figure data plotly.newPlot writes for ``div_id`` (a list of trace dicts)."""
    import json

    start = text.index(f'Plotly.newPlot(                        "{div_id}",')
    start = text.index("[", start)
    data, _ = json.JSONDecoder().raw_decode(text[start:])
    return data


def _arr(v):
    """A plotly data array: a list, or plotly's base64 typed-array encoding."""
    import base64

    if isinstance(v, dict) and "bdata" in v:
        a = np.frombuffer(base64.b64decode(v["bdata"]), dtype=np.dtype(v["dtype"]))
        return a.reshape([int(n) for n in str(v["shape"]).split(",")]) if "shape" in v else a
    return np.asarray(v, dtype=float)


def test_new_sections_render(run_dir):
    text = build_report(run_dir).read_text(encoding="utf-8")
    for title in ("(f) Convergence", "(g) Front designs in parallel coordinates",
                  "(h) Binding constraints on the front", "(i) MCDM pick against the weights"):
        assert title in text
    for div_id in ("fig-convergence", "fig-parcoords", "fig-active", "fig-mcdm"):
        assert text.count(f'id="{div_id}"') == 1
    assert "could not be built" not in text and ".csv is missing." not in text
    conv = _embedded(text, "fig-convergence")
    pooled = [t for t in conv if t.get("visible", True) is True]
    islands = [t for t in conv if t.get("visible") == "legendonly"]
    assert sorted(t["name"] for t in pooled) == ["z = 12", "z = 14"]
    assert len(islands) == 2 * ISLANDS and all(t["opacity"] < 1 for t in islands)
    par = _embedded(text, "fig-parcoords")[0]
    assert par["type"] == "parcoords"
    labels = [d["label"] for d in par["dimensions"]]
    assert labels[0] == "z" and labels[-2:] == ["OF1 [%]", "OF2 [-]"] and len(labels) == 10
    front = pd.read_csv(run_dir / "pareto.csv").query("front == 'teeth'")
    assert len(_arr(par["dimensions"][0]["values"])) == len(front)
    assert np.allclose(np.sort(_arr(par["dimensions"][-2]["values"])), np.sort(100.0 * front["of1"]))


def test_mcdm_sweep_ends_at_the_objective_minima(run_dir):
    front = pd.read_csv(run_dir / "pareto.csv").query("front == 'teeth'")
    for z, f in front.groupby("teeth"):
        F = f[["of1", "of2"]].to_numpy()
        if z == 12:
            assert len(F) >= 5                      # a real trade-off to sweep over
        for method in METHODS:
            w, idx = mcdm_sweep(F, method)
            assert len(w) == len(idx) == 21 and w[0] == 0.0 and w[-1] == 1.0
            assert F[idx[-1], 0] == F[:, 0].min()   # w = 1: the OF1 minimum
            assert F[idx[0], 1] == F[:, 1].min()    # w = 0: the OF2 minimum
            assert idx[10] == select(F, method, (0.5, 0.5)).index
    # the figure carries the same picks
    text = build_report(run_dir).read_text(encoding="utf-8")
    traces = [t for t in _embedded(text, "fig-mcdm") if t["name"] == "z = 12"]
    of1_trace = next(t for t in traces if t.get("yaxis", "y") == "y")
    F12 = front[front["teeth"] == 12][["of1", "of2"]].to_numpy()
    _, idx = mcdm_sweep(F12, "linear")
    assert np.allclose(_arr(of1_trace["y"]), 100.0 * F12[idx, 0])
    assert np.isclose(_arr(of1_trace["y"])[-1], 100.0 * F12[:, 0].min())


def test_mcdm_sweep_uses_campaign_method_and_weights(tmp_path):
    folder = make_run(tmp_path)
    (folder / "campaign.yaml").write_text(
        "name: w\nteeth: [12, 13, 14]\nmcdm: {method: asf, weights: [0.8, 0.2]}\n")
    text = build_report(folder).read_text(encoding="utf-8")
    assert "MCDM pick (&#x27;asf&#x27;)" in text or "MCDM pick ('asf')" in text
    stars = [t for t in _embedded(text, "fig-mcdm") if t["name"] == "campaign weights"]
    assert stars and all(np.allclose(_arr(t["x"]), [0.8]) for t in stars)


def test_active_fractions_hand_count():
    pareto = pd.DataFrame({
        "front": ["teeth"] * 5 + ["global"],
        "teeth": [12, 12, 12, 12, 14, 12],
        "of1": [0.01, 0.02, 0.03, 0.04, 0.01, 0.01], "of2": [4.0, 3.0, 2.0, 1.0, 5.0, 4.0],
        "active_constraints": ["eq298;eq299", "eq299", "", np.nan, "bc;eq299", "eq300"],
    })
    frac, counts, size = active_fractions(pareto)
    assert list(frac.columns) == ["eq298", "eq299", "bc"]     # global rows are not counted
    assert size.to_dict() == {"z = 12": 4, "z = 14": 1}
    assert counts.loc["z = 12"].to_dict() == {"eq298": 1, "eq299": 2, "bc": 0}
    assert frac.loc["z = 12"].to_dict() == {"eq298": 0.25, "eq299": 0.5, "bc": 0.0}
    assert frac.loc["z = 14"].to_dict() == {"eq298": 0.0, "eq299": 1.0, "bc": 1.0}


def test_active_fractions_of_the_run_match_a_count(run_dir):
    front = pd.read_csv(run_dir / "pareto.csv").query("front == 'teeth'")
    frac, _, size = active_fractions(front)
    for z, f in front.groupby("teeth"):
        lists = [str(v).split(";") if isinstance(v, str) and v else [] for v in f["active_constraints"]]
        for name in frac.columns:
            hand = sum(name in lst for lst in lists) / len(lists)
            assert frac.loc[f"z = {z}", name] == pytest.approx(hand)
        assert size[f"z = {z}"] == len(f)
    assert set(frac.columns) <= set(DESCRIPTIONS)
    text = build_report(run_dir).read_text(encoding="utf-8")
    heat = _embedded(text, "fig-active")[0]
    assert heat["type"] == "heatmap"
    assert np.allclose(_arr(heat["z"]), frac.to_numpy())
    hover = [c for row in heat["customdata"] for c in row]   # hover text: the descriptions
    for name in frac.columns:
        assert any(DESCRIPTIONS[name] in c for c in hover)


def test_without_convergence_and_active_columns_a_note(tmp_path):
    folder = make_run(tmp_path, with_convergence=False)
    p = pd.read_csv(folder / "pareto.csv").drop(columns="active_constraints")
    p.to_csv(folder / "pareto.csv", index=False)
    text = build_report(folder).read_text(encoding="utf-8")
    assert "convergence.csv is missing." in text
    assert "No convergence history is available" in text
    assert "pareto.csv has no active_constraints column" in text
    assert "could not be built" not in text
    assert 'id="fig-convergence"' not in text and 'id="fig-active"' not in text
    assert 'id="fig-parcoords"' in text and 'id="fig-mcdm"' in text


def test_tip_width_sweep_has_one_front_per_tw_and_teeth(tmp_path):
    folder = make_run(tmp_path)
    single = build_report(folder).read_text(encoding="utf-8")
    names = {t["name"] for t in _embedded(single, "fig-pareto")}
    assert {"z = 12", "z = 14", "global front", "selected (MCDM)"} <= names
    assert not any("TW" in n for n in names)
    # a TW sweep: the second tip width is the z = 12 front minus the designs below it
    p = pd.read_csv(folder / "pareto.csv")
    ev = pd.read_parquet(folder / "evaluations.parquet")
    tw2 = float(np.median(ev.loc[ev["feasible"] & (ev["teeth"] == 12), "tip_width"]))
    ok = ev[ev["feasible"] & (ev["tip_width"] >= tw2)]
    f2 = pd.concat([_front(ok[ok["teeth"] == z]) for z in (12, 14) if (ok["teeth"] == z).any()])
    p2 = pd.concat([p.assign(tip_width_min=0.0),
                    f2.assign(front="teeth", tip_width_min=tw2)[p.columns.tolist() + ["tip_width_min"]]],
                   ignore_index=True)
    p2.to_csv(folder / "pareto.csv", index=False)
    s = pd.read_csv(folder / "selected.csv").assign(tip_width_min=0.0)
    s.to_csv(folder / "selected.csv", index=False)
    text = build_report(folder).read_text(encoding="utf-8")
    names = [t["name"] for t in _embedded(text, "fig-pareto")]
    assert "TW = 0, z = 12" in names and "TW = 0, z = 14" in names
    assert f"TW = {tw2:g}, z = 12" in names
    assert "z = 12" not in names
    assert "could not be built" not in text
    mc = {t["name"] for t in _embedded(text, "fig-mcdm")}
    assert f"TW = {tw2:g}, z = 12" in mc
