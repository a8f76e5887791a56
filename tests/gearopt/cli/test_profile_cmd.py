"""``gearopt profile`` (gearopt.services): outline files in mm, CSV and DXF.

Independent numbers: Table 18 Gear 1 (z = 14, m = 2.5 mm): outer radius
r_a = 14 * 2.5 / 2 + 3.0 = 20.5 mm, root radius r_r = 17.5 - 3.15 = 14.35 mm (E3); the point
counts of gearmodel.profiles.outline.gear_outline / gearmodel.profiles.cutting.cut_involute_gear.
"""

import argparse

import numpy as np
import pandas as pd
import pytest
from shapely.geometry import Polygon

from gearopt.cli.profile import add_parser, run
from gearopt.errors import InputError

R_A_MM, R_R_MM = 20.5, 14.35


def _args(out, **kw):
    ns = dict(design="gear1", generator="analytic", steps=400, part="gear", out=str(out),
              overwrite=False)
    ns.update(kw)
    return argparse.Namespace(**ns)


def _csv(path):
    df = pd.read_csv(path)
    assert list(df.columns) == ["x_mm", "y_mm"]
    return df.to_numpy()


@pytest.mark.parametrize("generator", ["analytic", "cutting"])
def test_csv_gear_outline_in_mm(tmp_path, generator):
    out = tmp_path / f"g1-{generator}.csv"
    assert run(_args(out, generator=generator)) == 0
    pts = _csv(out)
    assert np.allclose(pts[0], pts[-1])                   # closed ring
    r = np.hypot(pts[:, 0], pts[:, 1])
    assert r.max() == pytest.approx(R_A_MM, abs=1e-6)
    assert r.min() == pytest.approx(R_R_MM, abs=1e-4)
    assert Polygon(pts).is_valid
    if generator == "analytic":
        from gearmodel.profiles.outline import gear_outline

        assert len(pts) == len(gear_outline(14, 0.0, 1.2, 1.26, np.radians(20), np.radians(20),
                                            0.16, 0.16, n_involute=80, n_fillet=60))


def test_csv_cutting_matches_analytic_area(tmp_path):
    a, c = tmp_path / "a.csv", tmp_path / "c.csv"
    run(_args(a))
    run(_args(c, generator="cutting", steps=200))
    pa, pc = Polygon(_csv(a)), Polygon(_csv(c))
    assert pc.symmetric_difference(pa).area < 1e-4 * pa.area


def test_csv_tooth_part(tmp_path):
    out = tmp_path / "tooth.csv"
    run(_args(out, part="tooth", generator="cutting", steps=100))
    pts = _csv(out)
    psi = np.arctan2(pts[:, 0], pts[:, 1])
    assert psi[0] == pytest.approx(-np.pi / 14, abs=1e-9)
    assert psi[-1] == pytest.approx(np.pi / 14, abs=1e-9)


@pytest.mark.parametrize("generator", ["analytic", "cutting"])
def test_dxf_lwpolyline(tmp_path, generator):
    ezdxf = pytest.importorskip("ezdxf")
    csv, dxf = tmp_path / "g.csv", tmp_path / "g.dxf"
    run(_args(csv, generator=generator, steps=150))
    assert run(_args(dxf, generator=generator, steps=150)) == 0
    doc = ezdxf.readfile(dxf)
    polys = list(doc.modelspace().query("LWPOLYLINE"))
    assert len(polys) == 1
    pl = polys[0]
    assert pl.closed
    xy = np.array([(p[0], p[1]) for p in pl.get_points("xy")])
    assert len(xy) == len(_csv(csv)) - 1                 # the CSV repeats its first point
    assert np.hypot(xy[:, 0], xy[:, 1]).max() == pytest.approx(R_A_MM, abs=1e-6)
    assert doc.units == ezdxf.units.MM


def test_input_errors(tmp_path):
    with pytest.raises(InputError, match="extension"):
        run(_args(tmp_path / "g.svg"))
    with pytest.raises(InputError, match="steps"):
        run(_args(tmp_path / "g.csv", generator="cutting", steps=9))
    out = tmp_path / "exists.csv"
    out.write_text("keep\n")
    with pytest.raises(InputError, match="overwrite"):
        run(_args(out))
    assert out.read_text() == "keep\n"                    # nothing written
    assert run(_args(out, overwrite=True)) == 0
    assert out.read_text().startswith("x_mm,y_mm")
    mu = tmp_path / "mu.yaml"
    mu.write_text("teeth: 14\nprofile_shift: 0.0\naddendum: 1.2\ndedendum: 1.26\n"
                  "pressure_angle_drive_deg: 20\npressure_angle_coast_deg: 20\n"
                  "fillet_radius_drive: 0.16\nfillet_radius_coast: 0.16\n")
    with pytest.raises(InputError, match="module_mm"):
        run(_args(tmp_path / "mu.csv", design=str(mu)))
    assert not (tmp_path / "mu.csv").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["exists.csv", "mu.yaml"]


def test_parser_wiring(tmp_path):
    p = argparse.ArgumentParser()
    sub = p.add_subparsers(dest="command")
    add_parser(sub)
    args = p.parse_args(["profile", "gear1", "--generator", "cutting", "--steps", "50",
                         "--out", str(tmp_path / "x.csv")])
    assert args.func is run and args.steps == 50 and args.generator == "cutting"
    assert args.func(args) == 0
    with pytest.raises(SystemExit):
        p.parse_args(["profile", "gear1", "--generator", "bogus", "--out", "x.csv"])


def test_other_families_write_their_outline(tmp_path):
    # Ref 3 (Table 4): the outline reaches the untruncated tip R + r = 18.774 mm (E19)
    out = tmp_path / "ref3.csv"
    assert run(argparse.Namespace(design="ref3", out=str(out))) == 0
    pts = np.loadtxt(out, delimiter=",", skiprows=1)
    assert np.hypot(pts[:, 0], pts[:, 1]).max() == pytest.approx(18.774, abs=5e-4)
    assert np.allclose(pts[0], pts[-1])                       # closed
    with pytest.raises(InputError, match="analytic"):
        run(argparse.Namespace(design="ref3", out=str(tmp_path / "x.csv"), generator="cutting"))
