"""``gearopt.services.opmap.parse_grid``: the grids of ``gearopt map`` (``A:B:N`` evenly
spaced with both ends, or a comma list), inclusive bounds and the refusal messages."""

from __future__ import annotations

import numpy as np
import pytest

from gearopt.errors import InputError
from gearopt.services.opmap import fmt_eta, parse_grid

FORM = r"allowed 'A:B:N' \(N from 1 to 200\) or a comma list of numbers"


def test_range_is_linspace_with_exact_ends():
    vals = parse_grid("0:1:11", "--pressures", 0, 5000)
    assert vals == np.linspace(0.0, 1.0, 11).tolist()
    assert vals[0] == 0.0 and vals[-1] == 1.0 and len(vals) == 11
    assert all(type(v) is float for v in vals)
    assert parse_grid(" 3000:500:6 ", "--speeds", 1, 1e5) == [3000, 2500, 2000, 1500, 1000, 500]
    assert parse_grid("750:9999:1", "--speeds", 1, 1e5) == [750.0]      # N = 1: A alone
    assert len(parse_grid("1:2:200", "--speeds", 1, 1e5)) == 200


def test_comma_lists():
    assert parse_grid("20, 250,", "--pressures", 0, 5000) == [20.0, 250.0]
    assert parse_grid("1e3,2.5e3", "--speeds", 1, 1e5) == [1000.0, 2500.0]
    assert parse_grid(7, "--speeds", 1, 1e5) == [7.0]
    assert parse_grid("0,5000", "--pressures", 0, 5000) == [0.0, 5000.0]   # bounds included


@pytest.mark.parametrize("text", ["1:2", "1:2:0", "1:2:201", "1:2:3:4", "a:2:3", "1:2:2.5",
                                  "10,x", "1;2"])
def test_malformed_grids_name_the_option_and_the_form(text):
    with pytest.raises(InputError, match=rf"^map: --speeds {text!r}: {FORM}$"):
        parse_grid(text, "--speeds", 1, 1e5)


@pytest.mark.parametrize("text", ["", " , ", "nan", "1,inf", "inf:5:1"])
def test_grids_without_finite_values(text):
    with pytest.raises(InputError, match=rf"^map: --pressures {text!r}: no finite values$"):
        parse_grid(text, "--pressures", 0, 5000)


def test_values_outside_the_bounds_name_the_first_one():
    with pytest.raises(InputError, match=r"^map: --pressures 6000: allowed \[0, 5000\]$"):
        parse_grid("10,6000,-1", "--pressures", 0, 5000)
    with pytest.raises(InputError, match=r"^map: --speeds 0: allowed \[1, 100000\]$"):
        parse_grid("0:1000:3", "--speeds", 1, 1e5)


def test_eta_format():
    assert fmt_eta(0.2) == "1 s" and fmt_eta(89.5) == "90 s"
    assert fmt_eta(90) == "1.5 min" and fmt_eta(600) == "10.0 min"
