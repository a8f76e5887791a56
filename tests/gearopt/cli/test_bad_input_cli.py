"""Bad input never escapes (issue 27): binary input files, output locations that cannot be
written, a folder given as a metrics file, step counts beyond simulate's limit, a malformed
scheduler address, a run folder whose ``selected.csv`` lacks columns, a campaign ``output``
that is a file, ``--n-jobs`` outside the campaign file's rule and a closed stdout.

Each case runs ``gearopt`` in-process (the ``gearopt_cli`` fixture) and checks status 2, one
``gearopt: error:`` line naming the option, field or file (and the allowed range), no
traceback, and nothing written or changed in the folder.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from gearopt.errors import InputError
from gearopt.inputs.campaign import load_campaign
from gearopt.storage.execution import MAX_JOBS, check_n_jobs, processes

ROOT = Path(__file__).resolve().parents[3]
QUICKSTART = ROOT / "campaigns" / "quickstart.yaml"

CSV = ("name,family,teeth,module_mm,profile_shift,addendum_mm,dedendum_mm,"
       "pressure_angle_drive_deg,pressure_angle_coast_deg,fillet_radius_drive_mm,"
       "fillet_radius_coast_mm\n"
       "gear1,involute-symmetric,14,2.5,0.0,3.0,3.15,20,20,0.4,0.4\n")
#: a quick simulation, so that a regression fails in seconds rather than after a full run
QUICK = ["--steps", "112", "--max-revolutions", "1", "--n-jobs", "1"]
#: a place nobody can write, not even root (sysfs refuses new entries)
SYS = Path("/sys")




@pytest.fixture
def binary(tmp_path):
    """A binary file named like a YAML input (bytes that are not UTF-8)."""
    f = tmp_path / "input.yaml"
    f.write_bytes(bytes(range(256)) * 4)
    return f


@pytest.fixture
def campaign(tmp_path):
    """``campaign(**changes)``: the quickstart campaign with ``changes``, as ``c.yaml``."""

    def write(**changes):
        data = yaml.safe_load(QUICKSTART.read_text())
        data.update(changes)
        f = tmp_path / "c.yaml"
        f.write_text(yaml.safe_dump(data, sort_keys=False))
        return f

    return write


@pytest.fixture
def fake_run(tmp_path):
    """A kinematic run folder with a ``selected.csv`` of one design (columns given)."""

    def make(columns):
        run = tmp_path / "run"
        run.mkdir()
        (run / "campaign.yaml").write_text("name: q\nfamily: involute-asymmetric\n")
        row = {"teeth": 12, "x": 0.1, "ha": 1.0, "hb": 1.25, "alpha_d_deg": 20.0,
               "alpha_c_deg": 20.0, "rho_d": 0.3, "rho_c": 0.3}
        keep = [c for c in row if c in columns]
        (run / "selected.csv").write_text(",".join(keep) + "\n"
                                          + ",".join(str(row[c]) for c in keep) + "\n")
        return run

    return make


# ---- 1. a binary design, simulation or campaign file ------------------------------------

@pytest.mark.parametrize("argv", [
    pytest.param(["evaluate", "{f}"], id="evaluate-design"),
    pytest.param(["evaluate", "{f}", "--json"], id="evaluate-design-json"),
    pytest.param(["profile", "{f}", "--out", "{d}/p.csv"], id="profile-design"),
    pytest.param(["geometry", "{f}", "--out", "{d}/g"], id="geometry-design"),
    pytest.param(["simulate", "{f}", "--out", "{d}/s"], id="simulate-file"),
    pytest.param(["map", "{f}", "--speeds", "1000", "--pressures", "50", "--out", "{d}/m"],
                 id="map-file"),
    pytest.param(["run", "{f}", "--out", "{d}/runs"], id="run-campaign"),
])
def test_a_binary_input_file_is_not_a_text_yaml_file(gearopt_cli, refused, tmp_path, binary, argv):
    argv = [a.format(f=binary, d=tmp_path) for a in argv]
    refused(tmp_path, *argv, parts=[str(binary), "not a text YAML file"])


def test_a_file_with_control_characters_is_not_a_text_yaml_file(gearopt_cli, refused, tmp_path):
    f = tmp_path / "d.yaml"
    f.write_bytes(b"name: x\nteeth: \x00\x01\x02\n")           # valid UTF-8, but NUL
    refused(tmp_path, "evaluate", f, parts=["d.yaml", "not a text YAML file"])


def test_a_binary_campaign_is_refused_by_load_campaign(binary):
    with pytest.raises(InputError, match="not a text YAML file"):
        load_campaign(binary)


# ---- 2. an --out that cannot be written, checked before any work ------------------------

@pytest.mark.skipif(not SYS.is_dir(), reason="no /sys")
@pytest.mark.parametrize("argv, out", [
    pytest.param(["evaluate", "{csv}", "--out"], "/sys/gearopt-test/m.csv", id="evaluate-csv"),
    pytest.param(["profile", "gear1", "--out"], "/sys/gearopt-test.csv", id="profile"),
    pytest.param(["geometry", "ref2-spur", "--steps", "110", "--n-jobs", "1", "--out"],
                 "/sys/gearopt-test", id="geometry"),
    pytest.param(["simulate", "gear1", *QUICK, "--out"], "/sys/gearopt-test", id="simulate"),
    pytest.param(["map", "ref2-spur", "--steps", "110", "--max-revolutions", "1", "--n-jobs",
                  "1", "--quiet", "--speeds", "1000", "--pressures", "50", "--out"],
                 "/sys/gearopt-test", id="map"),
    pytest.param(["run", "{camp}", "--quiet", "--out"], "/sys/gearopt-test", id="run"),
])
def test_an_out_that_cannot_be_written_is_refused_at_once(gearopt_cli, refused, tmp_path, campaign,
                                                          argv, out):
    (tmp_path / "d.csv").write_text(CSV)
    argv = [a.format(csv=tmp_path / "d.csv", camp=campaign()) for a in argv]
    line = refused(tmp_path, *argv, out, parts=["--out", out, "cannot write"])
    assert "allowed:" in line
    assert not Path(out).exists()


@pytest.mark.parametrize("argv", [
    pytest.param(["evaluate", "{csv}", "--out", "{d}/afile/m.csv"], id="evaluate-csv"),
    pytest.param(["profile", "gear1", "--out", "{d}/afile/p.csv"], id="profile"),
    pytest.param(["geometry", "ref2-spur", "--out", "{d}/afile/g"], id="geometry"),
    pytest.param(["simulate", "gear1", *QUICK, "--out", "{d}/afile/s"], id="simulate"),
    pytest.param(["simulate", "gear1", *QUICK, "--out", "{d}/afile"], id="simulate-on-a-file"),
])
def test_an_out_below_a_file_is_refused_at_once(gearopt_cli, refused, tmp_path, argv):
    (tmp_path / "d.csv").write_text(CSV)
    (tmp_path / "afile").write_text("keep me\n")
    argv = [a.format(csv=tmp_path / "d.csv", d=tmp_path) for a in argv]
    line = refused(tmp_path, *argv, parts=["--out", "afile"])
    assert "is a file" in line or "exists and is not empty" in line


# ---- 3. evaluate DESIGNS.csv --out FOLDER --overwrite ------------------------------------

@pytest.mark.parametrize("overwrite", [True, False])
def test_a_folder_as_metrics_file_is_refused_even_with_overwrite(gearopt_cli, refused, tmp_path,
                                                                 overwrite):
    (tmp_path / "d.csv").write_text(CSV)
    (tmp_path / "m.csv").mkdir()
    (tmp_path / "m.csv" / "kept.txt").write_text("earlier\n")
    argv = ["evaluate", tmp_path / "d.csv", "--out", tmp_path / "m.csv"]
    refused(tmp_path, *argv, *(["--overwrite"] if overwrite else []),
             parts=["evaluate: --out", "m.csv", "is a folder", "allowed:"])


# ---- 4. geometry / profile --steps beyond simulate's limit -------------------------------

@pytest.mark.parametrize("argv", [
    pytest.param(["geometry", "ref2-spur", "--out", "{d}/g", "--steps"], id="geometry"),
    pytest.param(["profile", "gear1", "--generator", "cutting", "--out", "{d}/p.csv",
                  "--steps"], id="profile-cutting"),
])
@pytest.mark.parametrize("steps", [10_000_000, 100_001])
def test_steps_are_capped_as_simulate_caps_them(gearopt_cli, refused, tmp_path, argv, steps):
    argv = [a.format(d=tmp_path) for a in argv]
    refused(tmp_path, *argv, steps,
             parts=[f"--steps {steps}", "too large", ".. 100000"])


def test_simulate_geometry_and_profile_share_one_step_limit(gearopt_cli, refused, tmp_path):
    refused(tmp_path, "simulate", "gear1", "--steps", "10000000",
             "--out", tmp_path / "s", parts=["--steps 10000000", ".. 100000"])


# ---- 5. map --scheduler in a form no scheduler has ---------------------------------------

@pytest.mark.parametrize("scheduler", ["bogus", "tcp://host", "http://host:8786", ""])
def test_a_malformed_scheduler_is_refused_before_the_map_folder(gearopt_cli, refused, tmp_path,
                                                                 scheduler):
    refused(tmp_path, "map", "ref2-spur", "--steps", "110", "--quiet",
             "--speeds", "1000", "--pressures", "50", "--scheduler", scheduler,
             "--out", tmp_path / "m", parts=["map: --scheduler", "tcp://HOST:PORT", "local"])
    assert not (tmp_path / "m").exists()


# ---- 6. verify: a selected.csv without the design columns --------------------------------

def test_verify_names_the_missing_columns_of_selected_csv(gearopt_cli, refused, tmp_path, fake_run):
    run = fake_run(["teeth", "ha", "hb", "alpha_d_deg", "rho_d"])          # no x
    line = refused(tmp_path, "verify", run, "--n-jobs", "1", "--quiet",
                    parts=["selected.csv", "missing column x", "needed:"])
    assert "KeyError" not in line


def test_verify_names_every_missing_column(gearopt_cli, refused, tmp_path, fake_run):
    run = fake_run(["teeth"])
    refused(tmp_path, "verify", run, "--quiet",
             parts=["selected.csv", "missing columns x, ha, hb, alpha_d_deg, rho_d"])


def test_verify_refuses_a_selected_csv_that_is_not_a_csv(gearopt_cli, refused, tmp_path, fake_run):
    run = fake_run(["teeth", "x", "ha", "hb", "alpha_d_deg", "rho_d"])
    (run / "selected.csv").write_bytes(bytes(range(256)))
    refused(tmp_path, "verify", run, "--quiet", parts=["selected.csv"])


# ---- 7. a campaign whose output is a file -------------------------------------------------

def test_a_campaign_output_that_is_a_file_isrefused(refused, tmp_path, campaign,
                                                     monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "results").write_text("keep me\n")
    f = campaign(output="results")
    refused(tmp_path, "run", f, "--quiet",
             parts=["output 'results'", "is a file, not a folder", "allowed:"])
    assert (tmp_path / "results").read_text() == "keep me\n"


def test_run_out_that_is_a_file_isrefused(refused, tmp_path, campaign):
    (tmp_path / "results").write_text("keep me\n")
    refused(tmp_path, "run", campaign(), "--quiet", "--out",
             tmp_path / "results", parts=["run: --out", "is a file, not a folder"])


# ---- 8. --n-jobs: the campaign file's rule, before any folder -----------------------------

def _jobs_argv(command, tmp_path, campaign, fake_run):
    return {
        "run": lambda: ["run", campaign(), "--quiet", "--out", tmp_path / "runs"],
        "verify": lambda: ["verify", fake_run(["teeth", "x", "ha", "hb", "alpha_d_deg",
                                               "rho_d"]), "--quiet"],
        "map": lambda: ["map", "ref2-spur", "--steps", "110", "--quiet", "--speeds", "1000",
                        "--pressures", "50", "--out", tmp_path / "m"],
        "simulate": lambda: ["simulate", "gear1", "--steps", "112", "--out", tmp_path / "s"],
        "geometry": lambda: ["geometry", "ref2-spur", "--steps", "110", "--out",
                             tmp_path / "g"],
    }[command]()


@pytest.mark.parametrize("command", ["run", "verify", "map", "simulate", "geometry"])
@pytest.mark.parametrize("n_jobs", [0, -5, -2, MAX_JOBS + 1])
def test_n_jobs_out_of_range_is_refused_before_any_folder(gearopt_cli, refused, tmp_path, campaign,
                                                          fake_run, command, n_jobs):
    argv = _jobs_argv(command, tmp_path, campaign, fake_run)
    refused(tmp_path, *argv, "--n-jobs", n_jobs,
             parts=[f"{command}: --n-jobs", f"n_jobs = {n_jobs}",
                    "allowed a positive number of processes, or -1 for all cores",
                    f"at most {MAX_JOBS}"])


@pytest.mark.parametrize("n_jobs", [-3, -2, 0, MAX_JOBS + 1, -1, 1, MAX_JOBS])
def test_command_line_and_campaign_file_share_the_n_jobs_rule(tmp_path, campaign, n_jobs):
    """What the YAML refuses the command line refuses, and what it accepts is accepted."""
    try:
        load_campaign(campaign(n_jobs=n_jobs))
        yaml_ok = True
    except InputError:
        yaml_ok = False
    try:
        check_n_jobs(n_jobs, "--n-jobs: ")
        cli_ok = True
    except InputError:
        cli_ok = False
    assert yaml_ok == cli_ok == (n_jobs == -1 or 1 <= n_jobs <= MAX_JOBS)


def test_n_jobs_minus_one_is_every_core():
    assert check_n_jobs(-1) == -1 and processes(-1) == (os.cpu_count() or 1)
    assert processes(3) == 3


# ---- 9. a closed stdout ends the command quietly -------------------------------------------

@pytest.mark.parametrize("argv", [["designs"], ["evaluate", "gear1"],
                                  ["evaluate", "gear1", "--json"]])
def test_a_closed_stdout_ends_quietly(argv):
    """``gearopt ... | head``: the reader is gone; no BrokenPipeError, status 0."""
    read, write = os.pipe()
    os.close(read)                                        # every write gets EPIPE
    try:
        proc = subprocess.run([sys.executable, "-m", "gearopt", *argv], stdout=write,
                              stderr=subprocess.PIPE, text=True, timeout=120)
    finally:
        os.close(write)
    assert "Traceback" not in proc.stderr and "BrokenPipeError" not in proc.stderr, proc.stderr
    assert proc.returncode == 0
