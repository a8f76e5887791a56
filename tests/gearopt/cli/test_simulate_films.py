"""``gearopt simulate --lateral reynolds``: the film outputs (summary block, films.npz, report
views) and the refused lateral inputs. One cheap real run (Ref 2 helical, 132
steps, 1 revolution, coarse mesh, 24 film steps)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import yaml

SIMULATIONS = Path(__file__).resolve().parents[3] / "campaigns" / "simulations"


@pytest.fixture(scope="session")
def films_yaml(simulation_file):
    def write(folder, **lateral):
        return simulation_file(folder, "ref2-helical-rt-films", 132, lateral=lateral,
                               solver={"max_revolutions": 1, "min_revolutions": 1})

    return write


@pytest.fixture(scope="module")
def films_run(tmp_path_factory, simulate_run, films_yaml):
    sim = films_yaml(tmp_path_factory.mktemp("films_yaml"), mesh="coarse", steps=24,
                    model="fixed")
    # the command-line switch turns the films on over the file's fixed gaps
    return simulate_run("films", sim, "--lateral", "reynolds", "--n-jobs", "1")


def test_summary_films_npz_and_report_carry_the_films(films_run):
    s = json.loads((films_run / "summary.json").read_text())
    lat = s["lateral"]
    for key in ("axial_film_force_driver_N", "axial_film_force_driven_N", "axial_total_driver_N",
                "axial_total_driven_N", "min_film_um", "film_torque_loss_Nm",
                "film_leakage_lpm", "film_ok", "balance_thrust_driver_N"):
        assert key in lat, key
    assert set(lat["min_film_um"]) == {"driver_top", "driver_bottom", "driven_top",
                                       "driven_bottom"}
    assert lat["film_ok"] is True
    # helical: the driver carries the pressure and the contact thrust, the driven gear's cancel
    # (Eq 259); the centred, untilted films cancel on each gear
    assert abs(lat["axial_total_driver_N"]) > 10.0 * abs(lat["axial_total_driven_N"])
    assert abs(lat["axial_film_force_driver_N"]) < 1e-6 * abs(lat["axial_total_driver_N"])
    assert lat["film_torque_loss_Nm"] > 0.0 and lat["film_leakage_lpm"] > 0.0
    with np.load(films_run / "films.npz") as z:
        assert z["fields"].shape[1:] == (4, len(z["points"]))
        assert z["gaps"].shape == z["fields"].shape
        assert np.allclose(z["gaps"], 20e-6)
        assert z["h_min"].shape == (24, 4)
        # the outlet-side spaces are at the delivery pressure: the fields span the pump's
        assert z["fields"].max() > 150e5 and z["fields"].min() < 10e5
    sim = yaml.safe_load((films_run / "simulation.yaml").read_text())
    assert sim["lateral"]["model"] == "reynolds"
    page = (films_run / "report.html").read_text()
    want = ["Film pressure of the four lateral films", "Gap height of the four lateral films",
            "Axial force components (Figure 155)", "Axial motion (static)",
            "thrust the axial balance must supply, driver"]
    assert [t for t in want if t not in page] == []


def test_the_report_is_rebuilt_from_the_folder(films_run):
    from gearopt.reports.simulation import rebuild_report

    before = (films_run / "report.html").read_text()
    rebuild_report(films_run)
    after = (films_run / "report.html").read_text()
    assert after.count("Film pressure of the four lateral films") == 1
    assert len(after) == pytest.approx(len(before), rel=0.01)


@pytest.mark.parametrize("lateral, message", [
    ({"gap_um": 0.1}, "lateral.gap_um"),
    ({"mesh": 20}, "lateral.mesh"),
    ({"pistons_mm": [12, -1]}, "lateral.pistons_mm"),
    ({"min_film_um": 30}, "lateral.min_film_um"),
    ({"axial": "float"}, "lateral.axial"),
])
def test_bad_lateral_input_names_the_field(tmp_path, gearopt_cli, films_yaml, lateral, message):
    code, stdout, stderr = gearopt_cli("simulate", films_yaml(tmp_path, **lateral), "--out",
                                       tmp_path / "out")
    assert code != 0 and message in stderr, stderr
    assert "Traceback" not in stderr
    assert not (tmp_path / "out").exists()


def test_cchgp_films_input_is_checked(tmp_path, gearopt_cli):
    """Ref 3 takes the films; its lateral section is checked as the involute
    pumps' (refused before any run, naming the field)."""
    d = yaml.safe_load((SIMULATIONS / "ref3.yaml").read_text())
    d["lateral"] = {"model": "reynolds", "gap_um": 0.1}
    f = tmp_path / "ref3.yaml"
    f.write_text(yaml.safe_dump(d, sort_keys=False))
    code, stdout, stderr = gearopt_cli("simulate", str(f), "--out", tmp_path / "out")
    assert code != 0 and "lateral.gap_um" in stderr, stderr
    assert "Traceback" not in stderr
    assert not (tmp_path / "out").exists()
