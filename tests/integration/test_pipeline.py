"""The campaign pipeline: run folders, evaluation log, fronts, determinism across n_jobs."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest
import yaml

from gearmodel import evaluate
from gearopt.campaign.runner import run_campaign
from gearopt.inputs.campaign import Campaign
from gearopt.problems.involute import InvolutePumpProblem
from gearopt.problems.space import DesignSpace
from gearopt.search.pareto import pareto_mask
from gearopt.search.seeding import island_pools
from gearopt.search.sobol import explicit_sobol, sobol_search

SMALL = dict(name="small", teeth=[12, 15], sobol={"n_designs": 4096},
             nsga2={"pop_size": 24, "generations": 15, "islands": 2}, seed=7)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    out = tmp_path_factory.mktemp("runs")
    c = Campaign(**SMALL)
    a = run_campaign(c, out_dir=out, n_jobs=1, verbose=False, report=False)
    b = run_campaign(c, out_dir=out, n_jobs=2, verbose=False, report=False)
    return c, a, b


def test_same_seed_same_front_for_any_n_jobs(runs):
    _, a, b = runs
    assert a != b                                    # a second run never reuses a folder
    assert (a / "pareto.csv").read_bytes() == (b / "pareto.csv").read_bytes()
    assert (a / "selected.csv").read_bytes() == (b / "selected.csv").read_bytes()


def test_run_folder_contents(runs):
    c, a, _ = runs
    for name in ("campaign.yaml", "meta.json", "evaluations.parquet", "pareto.csv", "selected.csv"):
        assert (a / name).is_file()
    assert not list(a.glob(".*.tmp"))
    resolved = yaml.safe_load((a / "campaign.yaml").read_text())
    assert resolved["teeth"] == [12, 15] and resolved["seed"] == 7
    assert resolved["bounds"]["alpha_d_deg"] == [0.0, 30.0]       # Table 14 default filled in
    meta = json.loads((a / "meta.json").read_text())
    assert meta["versions"]["pymoo"] and meta["seed"] == 7
    for tc in meta["tooth_counts"]:
        assert tc["sobol_designs"] == 4096
        assert 0 <= tc["sobol_feasible"] <= 4096


def test_evaluation_log_is_complete_and_consistent(runs):
    c, a, _ = runs
    ev = pq.read_table(a / "evaluations.parquet").to_pandas()
    meta = json.loads((a / "meta.json").read_text())
    for tc in meta["tooth_counts"]:
        sub = ev[ev.teeth == tc["teeth"]]
        assert len(sub) == tc["evaluations"]
        assert (sub.stage == "sobol").sum() == 4096
        # NSGA-II: pop_size offspring per generation and island (duplicates eliminated
        # before evaluation may make a generation slightly smaller)
        n_ga = (sub.stage == "nsga2").sum()
        assert 0 < n_ga <= 24 * 15 * 2
    # the logged objectives and feasibility are the model's, re-evaluated here
    row = ev[ev.stage == "nsga2"].iloc[:50]
    X = np.column_stack([row.x, row.ha, row.hb, np.radians(row.alpha_d_deg),
                         np.radians(row.alpha_c_deg), row.rho_d, row.rho_c])
    for z in row.teeth.unique():
        m = (row.teeth == z).to_numpy()
        e = evaluate(int(z), X[m])
        np.testing.assert_allclose(e.of1, row.of1[m], rtol=1e-12)
        np.testing.assert_array_equal(e.feasible, row.feasible[m])


def test_fronts_are_feasible_and_non_dominated(runs):
    c, a, _ = runs
    p = pd.read_csv(a / "pareto.csv")
    ev = pq.read_table(a / "evaluations.parquet").to_pandas()
    for z in (12, 15):
        f = p[(p.front == "teeth") & (p.teeth == z)]
        assert len(f) > 0
        assert pareto_mask(f[["of1", "of2"]].to_numpy()).all()
        feas = ev[(ev.teeth == z) & ev.feasible]
        # nothing feasible that was evaluated dominates a front point
        F = feas[["of1", "of2"]].to_numpy()
        for q in f[["of1", "of2"]].to_numpy():
            assert not np.any(np.all(F <= q, axis=1) & np.any(F < q, axis=1))
    g = p[p.front == "global"]
    assert len(g) > 0 and pareto_mask(g[["of1", "of2"]].to_numpy()).all()
    sel = pd.read_csv(a / "selected.csv")
    assert list(sel.teeth) == [12, 15]
    assert (sel.contact_ratio >= 1.0).all() and (sel.tip_width >= 0.0).all()


def test_explicit_sobol_satisfies_eqs_291_297():
    p = InvolutePumpProblem(14)
    X, drawn = explicit_sobol(p, 5000, seed=3)
    assert len(X) == 5000 and drawn >= 5000
    assert p.space.explicit_ok(14, X).all()
    assert np.all((X >= p.xl) & (X <= p.xu))
    X2, _ = explicit_sobol(p, 5000, seed=3)
    np.testing.assert_array_equal(X, X2)                 # same seed, same designs


def test_symmetric_family_ties_the_flanks():
    s = DesignSpace.create("involute-symmetric")
    assert s.names == ("x", "ha", "hb", "alpha_d_deg", "rho_d")
    M = s.to_model(np.array([[0.1, 1.0, 1.2, 0.3, 0.2]]))
    assert M[0, 3] == M[0, 4] and M[0, 5] == M[0, 6]


def test_island_pools_cover_the_feasible_designs():
    p = InvolutePumpProblem(12)
    sob = sobol_search(p, 1 << 14, seed=5)
    pools = island_pools(p, sob.X, sob.F, sob.G, 4, seed=1)
    feas = np.nonzero(sob.feasible)[0]
    got = np.concatenate([pl[np.isin(pl, feas)] for pl in pools])
    assert sorted(got) == sorted(feas)                   # each feasible design in one pool
    assert all(len(pl) > 0 for pl in pools)


def test_a_box_with_no_buildable_design_ends_with_a_reason(tmp_path):
    # r_a = z/2 + x + h_a <= 5.1 < r_b = 6 cos(alpha) for alpha <= 30 deg: Eq 296 fails
    c = Campaign(name="empty", teeth=[12], bounds={"x": [-1.0, -0.9], "ha": [0.0, 0.1]},
                 sobol={"n_designs": 1024}, nsga2={"pop_size": 10, "generations": 3, "islands": 2})
    run_dir = run_campaign(c, out_dir=tmp_path, verbose=False, report=True)
    meta = json.loads((run_dir / "meta.json").read_text())
    assert any("eq296" in w for w in meta["warnings"])
    assert pd.read_csv(run_dir / "selected.csv").empty
    assert (run_dir / "report.html").is_file()
