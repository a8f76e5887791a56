"""``gearopt.services.verify``: sizing a kinematic pick to a displacement (Eq 125's mean flow,
``V = 2 pi q m^2 b``) and reading the picks of a run folder.

Independent references: Gear 1 (Table 18) in module units, whose closed-form mean flow is
``q = r_a^2 - r'_p^2 - (pi K)^2/12`` (Eq 126) and whose displacement at m = 2.5 mm,
b = 35 mm is 24.8204 cc/rev.
"""

from __future__ import annotations

import math

import pandas as pd
import pytest
import yaml

from gearmodel import evaluate
from gearopt.errors import InputError
from gearopt.services.verify import load_picks, size_pair

#: Gear 1 of Table 18 as a row of selected.csv (user units)
GEAR1 = {"teeth": 14, "x": 0.0, "ha": 1.2, "hb": 1.26, "alpha_d_deg": 20.0,
         "alpha_c_deg": 20.0, "rho_d": 0.16, "rho_c": 0.16}
#: an asymmetric pick (Table 15, z = 14)
T15 = {"teeth": 14, "x": -0.0998, "ha": 1.5040, "hb": 1.6180, "alpha_d_deg": 20.933,
       "alpha_c_deg": 17.992, "rho_d": 0.3262, "rho_c": 0.2770}


def _q_gear1():
    pk = math.pi * math.cos(math.radians(20)) / 2
    return 8.2 ** 2 - 7.0 ** 2 - pk ** 2 / 12


def _displacement_cc(pair):
    """2 pi q m^2 b with q of gearmodel.evaluate (module units) [cc/rev]."""
    q = float(evaluate(pair.teeth, pair.variables()[None, :]).mean_flow[0])
    return 2 * math.pi * q * pair.module ** 2 * pair.width * 1e6


@pytest.mark.parametrize("cc, modules", [(20.0, 10.0), (24.8204, 14.0), (150.0, 6.0)])
def test_sized_pair_has_the_requested_displacement(cc, modules):
    pair = size_pair(GEAR1, displacement_cc=cc, width_modules=modules)
    assert pair.width == pytest.approx(modules * pair.module, rel=1e-15)
    assert _displacement_cc(pair) == pytest.approx(cc, rel=1e-12)
    m = (cc * 1e-6 / (2 * math.pi * _q_gear1() * modules)) ** (1 / 3)      # closed form
    assert pair.module == pytest.approx(m, rel=1e-12)
    assert pair.metrics()["displacement"] * 1e6 == pytest.approx(cc, rel=1e-9)
    assert pair.center_distance is None                                  # dual flank


def test_sized_asymmetric_pick_keeps_its_variables():
    pair = size_pair(pd.Series(T15))
    assert pair.teeth == 14 and pair.name == "z14-x-0.0998"
    assert (pair.profile_shift, pair.addendum, pair.dedendum) == (-0.0998, 1.5040, 1.6180)
    assert pair.alpha_d == math.radians(20.933) and pair.alpha_c == math.radians(17.992)
    assert (pair.rho_d, pair.rho_c) == (0.3262, 0.2770)
    assert _displacement_cc(pair) == pytest.approx(20.0, rel=1e-12)


def test_given_module_and_width_reproduce_table18():
    pair = size_pair(GEAR1, module_mm=2.5, width_mm=35.0)
    assert (pair.module, pair.width) == (2.5e-3, 35e-3)
    assert _displacement_cc(pair) == pytest.approx(24.8204, abs=5e-5)
    assert size_pair(GEAR1, module_mm=2.0).width == pytest.approx(20e-3)   # 10 modules


def test_symmetric_row_without_coast_columns():
    row = pd.Series({k: v for k, v in GEAR1.items() if k not in ("alpha_c_deg", "rho_c")})
    pair = size_pair(row)
    assert pair.alpha_c == pair.alpha_d and pair.rho_c == pair.rho_d
    row = pd.Series({**GEAR1, "rho_c": float("nan")})
    assert size_pair(row).rho_c == 0.16


def _run(folder, family="involute-asymmetric", selected=None, pareto=None):
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "campaign.yaml").write_text(yaml.safe_dump({"name": "t", "family": family}))
    if selected is not None:
        pd.DataFrame(selected).to_csv(folder / "selected.csv", index=False)
    if pareto is not None:
        pd.DataFrame(pareto).to_csv(folder / "pareto.csv", index=False)
    return folder


def test_load_picks_reads_selected_or_the_global_front(tmp_path):
    rows = [dict(GEAR1, of1=0.03, of2=27.6), dict(T15, of1=0.024, of2=22.4)]
    run = _run(tmp_path / "r", selected=rows,
               pareto=[dict(rows[0], front="global"), dict(rows[1], front="z14-tw0"),
                       dict(T15, x=float("nan"), front="global")])
    family, df = load_picks(run)
    assert family == "involute-asymmetric" and len(df) == 2
    assert df["x"].tolist() == [0.0, -0.0998]
    family, df = load_picks(run, front=True)
    assert len(df) == 1 and df.loc[0, "ha"] == 1.2 and df.loc[0, "front"] == "global"


def test_load_picks_refusals(tmp_path):
    with pytest.raises(InputError, match="no campaign.yaml"):
        load_picks(tmp_path)
    with pytest.raises(InputError, match="family 'cosine'.*involute"):
        load_picks(_run(tmp_path / "c", family="cosine", selected=[{"teeth": 10, "beta": 1.1}]))
    with pytest.raises(InputError, match="no selected.csv"):
        load_picks(_run(tmp_path / "n"))
    with pytest.raises(InputError, match="no pareto.csv"):
        load_picks(_run(tmp_path / "p", selected=[GEAR1]), front=True)
    with pytest.raises(InputError, match="holds no design"):
        load_picks(_run(tmp_path / "e", selected=[dict(GEAR1, x=float("nan"))]))
