"""``gearopt ripple`` (Chapter 7): the closed-form model end to end, its conservation checks,
the load's limits, refusals; the Figure 196 superposition against the simulator (slow).

References: the mean pressurization flow of the spaces (2N C1 dp per revolution; Eq 270
itself takes the displacement, tests/gearopt/services/test_ripple_eq270.py), the closed forms
of the load (a capacitive divider at high frequency), the printed Ref 1 phase delay (9.338 deg)
and the full simulator.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

ROOT = Path(__file__).resolve().parents[3]
SIMULATIONS = ROOT / "campaigns" / "simulations"
KEYS = ("tau1_s", "tau2_s", "phase_delay_deg", "r1_pa_s_m3", "s1_p2p_lpm", "s2_p2p_lpm",
        "total_p2p_lpm", "pressurization_onsets_deg", "circuit_elements")


@pytest.fixture(scope="module")
def helical_rt(tmp_path_factory):
    """The shipped Ref 2 helical RT file through the API (what the command runs)."""
    from gearopt.api import ripple_design

    out = tmp_path_factory.mktemp("ripple") / "run"
    summary, _, _ = ripple_design(str(SIMULATIONS / "ref2-helical-rt.yaml"), out=out)
    return out, json.loads(json.dumps(summary, default=float))


def test_ripple_writes_its_folder(helical_rt, gearopt_cli, tmp_path):
    out, api = helical_rt
    for name in ("summary.json", "harmonics.csv", "series.parquet", "report.html"):
        assert (out / name).is_file()
    summary = json.loads((out / "summary.json").read_text())
    for key in KEYS:
        assert key in summary
    assert summary["harmonics"]["order_per_rev"][:2] == [11, 22]
    assert api["tau1_s"] == pytest.approx(summary["tau1_s"])
    code, text, err = gearopt_cli("ripple", "ref2-spur", "--delta-p-bar", "50", "--json",
                                  "--out", str(tmp_path / "cli"))
    assert code == 0, err
    printed = json.loads(text)
    assert printed["delta_p_bar"] == 50 and (tmp_path / "cli" / "report.html").is_file()
    h = pd.read_csv(out / "harmonics.csv")
    assert list(h["order_per_rev"][:3]) == [11, 22, 33]
    for col in ("s1_amp_lpm", "s2_amp_lpm", "total_amp_lpm", "s1_phase_deg",
                "load_impedance_mag", "load_impedance_phase_deg"):
        assert col in h.columns
    series = pd.read_parquet(out / "series.parquet")
    assert np.allclose(series["total_m3s"], series["s1_m3s"] + series["s2_m3s"], atol=1e-15)
    page = (out / "report.html").read_text()
    assert "Ripple-source model (Chapter 7)" in page and "<h2>Superposition</h2>" in page


def test_pressurization_conserves_the_eq270_flow(helical_rt):
    """Both gears lend 2N C1 dp per revolution (Eq 270's share per space) less what the
    leakage pre-pressurized on the casing arc: N C1 (dp - p_on) per gear; the linear modes
    integrate to C1 (dp - p_on) exactly, the orifice pulses to it within the quadrature."""
    _, s = helical_rt
    assert s["pressurization_volume_ratio"] == pytest.approx(1.0, abs=1e-8)
    share = 0.5 * sum(s["pulse_share"])
    assert 0.0 < share < 0.5                          # a 65 um tip gap: most comes by leakage
    assert s["s2_mean_lpm"] == pytest.approx(s["space_pressurization_mean_lpm"] * share,
                                             rel=2e-2)
    e = s["circuit_elements"]
    assert s["space_pressurization_mean_lpm"] == pytest.approx(
        -2 * 11 * e["space_capacitance_m3_per_pa"] * 200e5 * 2000 / 60 * 6e4, rel=1e-9)


def test_rt_load_is_a_capacitive_divider_at_the_ripple_frequencies(helical_rt):
    """The outlet port (Eq 274, small R_p) into a line whose restriction R_r is shorted by its
    capacitance (omega C_l R_r >> 1): |Z| -> 1 + C_o / C_l, arg Z -> 0."""
    out, s = helical_rt
    e = s["circuit_elements"]
    w = 11 * 2000 * math.pi / 30
    assert w * e["line_capacitance_m3_per_pa"] * e["restriction_resistance_pa_s_m3"] > 10
    h = pd.read_csv(out / "harmonics.csv")
    limit = 1 + e["pump_capacitance_m3_per_pa"] / e["line_capacitance_m3_per_pa"]
    assert h["load_impedance_mag"].iloc[-1] == pytest.approx(limit, rel=1e-3)
    assert abs(h["load_impedance_phase_deg"].iloc[-1]) < 1.0


def test_symmetric_dual_flank_gears_delay_half_a_pitch(helical_rt):
    _, s = helical_rt
    assert s["phase_delay_deg"] == pytest.approx(180 / 11, abs=0.05)
    assert s["phase_delay_geometry_deg"] == pytest.approx(180 / 11, abs=1e-9)


def test_ref1_phase_delay_from_the_openings():
    """Ref 1 at 33.36 mm: the radial-passage onsets of the chamber table reproduce the printed
    9.338 deg. Tolerance 0.05 deg: the onsets are interpolated on a 1.25 deg grid."""
    from gearopt.services.ripple import estimate
    from gearopt.services.simulate import prepare_input

    prep = prepare_input("ref1", {"delta_p_bar": 100.0, "grooves": "none"})
    s, *_ = estimate(prep)
    assert s["phase_delay_geometry_deg"] == pytest.approx(9.338, abs=5e-4)
    assert s["phase_delay_deg"] == pytest.approx(9.338, abs=0.05)


def test_ripple_refuses_bad_input(tmp_path, helical_rt, gearopt_cli):
    out, _ = helical_rt
    code, _, err = gearopt_cli("ripple", "ref2-spur", "--out", str(out))
    assert code == 2 and "not empty" in err
    code, _, err = gearopt_cli("ripple", "ref2-spur", "--speed-rpm", "-5", "--out",
                               str(tmp_path / "a"))
    assert code == 2 and "speed_rpm" in err
    code, _, err = gearopt_cli("ripple", "ref2-spur", "--n-jobs", "0", "--out", str(tmp_path / "b"))
    assert code == 2 and "n-jobs" in err
    code, _, err = gearopt_cli("ripple", "ref3", "--out", str(tmp_path / "c"))
    assert code == 2 and "CCHGP" in err
    for name in "abc":
        assert not (tmp_path / name).exists()


def test_api_returns_the_same_model():
    from gearopt.api import ripple_design

    s, series, harm = ripple_design("ref2-spur", delta_p_bar=100.0, s2="linear")
    assert s["s2_form"] == "linear"
    assert np.allclose(series["s2_m3s"], series["s2_linear_m3s"])
    assert s["delta_p_bar"] == pytest.approx(100.0)
    assert len(harm["order_per_rev"]) == len(harm["s2_amp_lpm"])


@pytest.mark.slow
def test_figure196_superposition_of_the_single_dc_problem(tmp_path, gearopt_cli):
    """Ref 2 helical, 2000 rpm / 200 bar, RT, sealed spaces without a
    backflow groove (Section 7.3.1): S1 (Eq 128/147 through the load) + S2 (each space
    pressurized through its opening) reproduce the simulated outlet-flow ripple within 25 %
    RMS of the simulated ripple RMS."""
    out = tmp_path / "fig196"
    code, text, err = gearopt_cli("ripple", str(SIMULATIONS / "ref2-helical-rt-single-dc.yaml"),
                                  "--validate", "--n-jobs", "2", "--json", "--out", str(out))
    assert code == 0, err
    v = json.loads(text)["validation"]
    assert v["superposition_rms_error"] <= 0.25
    # the simulated pressurization lends Eq 270's flow: its mean matches the model's
    s = json.loads(text)
    assert v["simulated_s2_mean_lpm"] == pytest.approx(s["s2_mean_lpm"], rel=0.05)


def test_a_backflow_groove_reaches_the_simulator(tmp_path):
    """A groove-layout file with ``backflow_sectors`` gives the network its HS openings
    (Table 6), in m^2."""
    import yaml

    from gearopt.services.simulate import build_table, groove_openings

    f = tmp_path / "bf.yaml"
    f.write_text(yaml.safe_dump({"kind": "section4.4", "backflow_sectors": {
        "lead_deg": 18, "lag_deg": 4, "inner": 4.9, "outer": 5.7}}))
    from gearopt.services.simulate import prepare_input

    prep = prepare_input("ref2-spur", {"grooves": str(f), "steps": 110,
                                       "center_distance_mm": 31.79})
    g = groove_openings(prep, build_table(prep))
    assert {"HG1", "LG1", "HS1", "HS2"} <= set(g)
    m = prep.pair.module
    assert 0.0 < g["HS1"].max() < (5.7 - 4.9) * 5.7 * math.radians(22) * m * m * 2


def test_impedance_study_recovers_a_known_s2_impedance(tmp_path, monkeypatch):
    """The study's plumbing on synthetic runs: every configuration's RT S2 is its VT S2
    divided by a known impedance Z = 2 (1 + 0.3 i) at every harmonic; the study recovers it,
    and its ratio to the S1 impedance of the circuit. The configurations carry the leakage and
    groove settings of Section 7.3.2."""
    from gearopt.services import impedance as study_svc
    from gearopt.services import ripple as svc
    from gearopt.services.simulate import build_table, prepare_input

    prep = prepare_input("ref2-spur", {"steps": 110, "circuit": "RT",
                                           "center_distance_mm": 31.79})
    table = build_table(prep)
    n = table.teeth * 384
    th = 2 * np.pi * np.arange(n) / n
    s1 = 1e-5 * np.cos(22 * th)
    s2 = 3e-5 * np.cos(22 * th + 0.4) + 1e-5 * np.cos(44 * th - 1.0) + 4e-6 * np.cos(66 * th)
    z_true = 2.0 * (1 + 0.3j)
    seen = []

    def fake(p, tab, m):
        seen.append(p)
        base = 5e-4 + s1
        if p.operating_point.delta_p == 0.0:
            return base, {"volumetric_efficiency": 1.0}
        if p.circuit == "VT":
            return base + s2, {"volumetric_efficiency": 0.9}
        s1_rt = svc.kinematic_solution(base, p, svc.kinematic_prep(p), tab)
        spec = np.fft.rfft(s2)
        spec[1:] /= z_true
        return s1_rt + np.fft.irfft(spec, m), {"volumetric_efficiency": 0.9}

    monkeypatch.setattr(study_svc, "simulated_outlet_flow", fake)
    out = tmp_path / "imp"
    out.mkdir()
    study = study_svc.impedance_study(prep, table, out, n_jobs=1)
    assert study["orders_per_rev"] == [22, 44, 66]
    assert len(seen) == 12 and (out / "backflow-grooves.yaml").is_file()
    leak = {(p.leakage.enabled, p.leakage.radial_clearance) for p in seen}
    assert leak == {(False, None), (True, 15e-6)}
    assert sum(p.leakage.eccentricity1 == (0.0, -15e-6) for p in seen) == 3
    assert sum(str(p.grooves).endswith("backflow-grooves.yaml") for p in seen) == 9
    for rec in study["configurations"].values():
        np.testing.assert_allclose(rec["impedance_mag"], abs(z_true), rtol=1e-9)
        np.testing.assert_allclose(rec["impedance_phase_deg"], math.degrees(np.angle(z_true)),
                                   atol=1e-7)
        np.testing.assert_allclose(rec["ratio_to_s1_mag"],
                                   abs(z_true) / np.array(study["s1_impedance_mag"]), rtol=1e-9)
