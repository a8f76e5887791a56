"""``gearopt run`` prints its table of selected designs in full when stderr is not a terminal."""

from __future__ import annotations

import contextlib
import io

import pandas as pd

from gearopt.cli.run import _summary


def test_selected_table_is_not_cut_in_a_pipe(tmp_path):
    row = {"teeth": 12, "x": -0.211712345, "ha": 1.361712345, "hb": 1.514712345,
           "alpha_d_deg": 26.1151234, "alpha_c_deg": 22.4111234, "rho_d": 0.0798123,
           "rho_c": 0.0699123, "of1": 0.1234567, "of2": 3.456789, "contact_ratio": 1.000012,
           "tip_width": 1.0e-6, "backlash_check": 1.000001, "active_constraints": "eq299;eq298",
           "mcdm_method": "linear", "extreme": False, "tip_width_min": 0.0,
           "pitch_radius_dual_flank": 6.1}
    pd.DataFrame([row, {**row, "teeth": 13}]).to_csv(tmp_path / "selected.csv", index=False)
    err = io.StringIO()                                 # not a tty: a CI log, a pipe
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        _summary(tmp_path, 1.0)
    text = err.getvalue()
    assert "…" not in text
    for cell in ("12.3457", "3.4568", "-0.2117", "26.1151", "1.0000", "eq299 eq298"):
        assert cell in text
