"""User-facing design records: radii that lie on the gear."""

from __future__ import annotations

import numpy as np

from gearmodel import GearPair
from gearmodel.design.evaluation import evaluate
from gearopt.inputs.design import evaluate_design

# a z = 19 design at the edge of the Table 14 box (drive pressure angle 1e-7 rad): the
# involute/fillet meeting point of Eq 17 lies far outside the gear (r_uc ~ 2e6 module units)
EDGE = (1.489983551932733, 0.1811364724644413, 1.7321539385608389, 1.0475094914808026e-07,
        0.0012029018546730985, 0.4618761725560316, 0.4191196390346715)


def test_degenerate_design_reports_an_undercut_radius_on_the_gear():
    raw = evaluate(19, np.array([EDGE]))
    assert raw.r_uc_drive[0] > 10 * raw.outer_radius[0]        # the model value is off the gear
    rec = evaluate_design(GearPair(19, *EDGE))
    assert rec["feasible"] is False and rec["reasons"]
    for key in ("r_uc_drive", "r_uc_coast"):
        assert rec["root_radius"] <= rec[key] <= rec["outer_radius"]


def test_ordinary_design_record_is_unchanged_by_the_clip():
    from gearmodel.data.design_files import load_design

    pair = load_design("gear1")
    rec = evaluate_design(pair)
    raw = evaluate(pair.teeth, pair.variables()[None, :])
    assert rec["r_uc_drive"] == raw.r_uc_drive[0]
    assert rec["r_uc_coast"] == raw.r_uc_coast[0]
