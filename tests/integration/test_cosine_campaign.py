"""The cosine family as a campaign (Section 8.2): the optimum sits at the Eq 49 bound and
reproduces Table 17."""

from __future__ import annotations

import pandas as pd
import pytest

from gearopt.campaign.runner import run_campaign
from gearopt.inputs.campaign import Campaign, load_campaign

# Table 17 of the dissertation: optimised non-uniformity [%]
TABLE17 = {8: 5.233, 12: 3.308, 17: 2.202}


def test_cosine_campaign_reproduces_table17(tmp_path):
    c = Campaign(name="cos", family="cosine", teeth=sorted(TABLE17), sobol={"n_designs": 32},
                 nsga2={"pop_size": 8, "generations": 5, "islands": 1},
                 mcdm={"weights": [1.0, 0.0]}, n_jobs=2)
    run_dir = run_campaign(c, out_dir=tmp_path, verbose=False, report=True)
    sel = pd.read_csv(run_dir / "selected.csv").set_index("teeth")
    for z, printed in TABLE17.items():
        # the printed values have four significant digits
        assert 100 * sel.loc[z, "of1"] == pytest.approx(printed, rel=1e-3)
        # a 5-generation NSGA-II gets within 1e-4 of the bound; both objectives fall with beta
        assert sel.loc[z, "beta"] == pytest.approx(sel.loc[z, "beta_max"], rel=1e-4)
    assert (run_dir / "report.html").stat().st_size > 0


def test_shipped_table17_campaign_loads():
    from pathlib import Path

    c = load_campaign(Path(__file__).resolve().parents[2] / "campaigns" / "table17_cosine.yaml")
    assert c.family == "cosine" and c.tooth_counts == list(range(8, 18))
    space = c.space(10)
    assert space.names == ("beta",)
    lo, hi = space.bounds[0][1]
    assert lo == pytest.approx(1.07277, abs=5e-6) and hi == pytest.approx(1.15445, abs=5e-6)
