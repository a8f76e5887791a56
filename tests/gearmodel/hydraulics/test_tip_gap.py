"""The radial tip-gap law of the tooth outline (gearmodel.hydraulics.tip_gap) against closed
forms: Table 6's flat land, the cylinder-plane lubrication flow, a wedge's Couette flow, and
the finite limit of a pointed tip."""

import numpy as np
import pytest

from gearmodel.hydraulics.gap import conductance_flow, gap_flow
from gearmodel.hydraulics.tip_gap import (
    TipGapLaw,
    gap_integrals,
    outline_recession,
    tip_gap_flow,
)

MU, RHO = 0.03, 870.0          # ISO VG 46 near 50 deg C [Pa s], [kg/m^3]
H0 = 20e-6


def trapezoid(land, slope, depth=3e-3):
    """Recession of a land of width ``land`` with straight flanks of slope ``slope`` (a
    radial wall for a very large slope) down to ``depth`` [m]."""
    run = depth / slope
    s = np.array([-0.5 * land - run, -0.5 * land, 0.5 * land, 0.5 * land + run])
    d = np.array([depth, 0.0, 0.0, depth])
    return s, d


def test_a_flat_land_between_radial_walls_is_table_6():
    """Table 6: ``Q = h^3 b dp / (12 mu L)`` exactly without the entrance and exit losses; a
    land of 0.3 module (m = 3 mm) at 20 um stays within 1 % of it with them at 50 bar, and
    the losses take the predicted share ``2 / (1 + sqrt(1 + K Re h / (6 L)))``
    (``Re = rho h u / mu`` of the laminar mean speed) at 200 bar."""
    L, b = 0.3 * 3e-3, 20e-3
    s, d = trapezoid(L, 1e9)
    for dp in (50e5, 200e5):
        table6 = gap_flow(dp, 0.0, H0, L, b, 0.0, MU)
        lam = tip_gap_flow(dp, 0.0, H0, s, d, b, 0.0, MU, RHO, loss=0.0)
        assert lam == pytest.approx(table6, rel=1e-6)
        full = tip_gap_flow(dp, 0.0, H0, s, d, b, 0.0, MU, RHO)
        re_h_l = RHO * H0 ** 4 * dp / (12.0 * MU ** 2 * L ** 2)      # Re h / L
        assert full / table6 == pytest.approx(2.0 / (1.0 + np.sqrt(1.0 + 1.5 * re_h_l / 6.0)),
                                              rel=1e-6)
        if dp == 50e5:
            assert full == pytest.approx(table6, rel=0.01)


def test_a_real_tooth_adds_the_wedge_end_corrections_of_its_flanks(design_data):
    """Ref 2 spur's outline: the pressure flow of the land plus its two flanks is Table 6's
    land in series with the two wedges ``int ds / (h0 + c s)^3 = 1 / (2 c h0^2)`` of the flank
    slopes ``c`` at the land's edges (within 1 %), and tends to Table 6 as the land grows."""
    from gearmodel.chambers.table import involute_table
    from gearmodel.data.design_files import load_design

    tab = involute_table(load_design("ref2-spur"), n_steps=110, outlines=False)
    s, d = tab.tip_profile["s"], tab.tip_profile["delta"]
    land = 2.0 * tab.outer_radius * tab.tip_half_angle
    flat = np.flatnonzero(d <= 1e-12)
    i0, i1 = flat.min(), flat.max()
    c0 = (d[i0 - 1] - d[i0]) / (s[i0] - s[i0 - 1])
    c1 = (d[i1 + 1] - d[i1]) / (s[i1 + 1] - s[i1])
    for h in (5e-6, 20e-6):
        i3 = gap_integrals(s, d, h, 3)
        closed = land / h ** 3 + 1.0 / (2.0 * c0 * h ** 2) + 1.0 / (2.0 * c1 * h ** 2)
        assert i3 == pytest.approx(closed, rel=0.01)
        assert 0.95 < (land / h ** 3) / i3 < 1.0


def circle_tip(ra, rt, n=20001, half=0.4):
    """A gear outline (one tooth per call) whose tip is a circular arc of radius ``rt``
    touching the tip circle ``ra`` at angle 0, on [-half, half] rad of the gear."""
    c = ra - rt
    th = np.linspace(-half, half, n)
    # the arc's radius at polar angle th: intersection of the ray with the small circle
    r = c * np.cos(th) + np.sqrt(np.maximum(rt ** 2 - (c * np.sin(th)) ** 2, 0.0))
    r = np.where(np.abs(c * np.sin(th)) < rt, r, c * np.cos(th))
    return np.column_stack([r * np.cos(th), r * np.sin(th)])


def test_a_rounded_tip_is_the_cylinder_plane_lubrication_flow():
    """A circular tip of radius ``R_t`` on a tip circle ``r_a``: along the tip circle
    ``delta = s^2 / (2 R)`` with ``R = R_t r_a / (r_a - R_t)``, and the pressure flow of a
    cylinder on a plane, ``Q = b dp h0^(5/2) / (12 mu (3 pi / 8) sqrt(2 R))``, within 1 %."""
    ra, rt, b, dp = 20e-3, 2e-3, 10e-3, 100e5
    xy = circle_tip(ra, rt)
    s, d = outline_recession(xy, 1, depth=0.5 * rt)
    assert d.min() == pytest.approx(0.0, abs=1e-15)
    R = rt * ra / (ra - rt)
    for h in (5e-6, 20e-6, 50e-6):
        q = tip_gap_flow(dp, 0.0, h, s, d, b, 0.0, MU, RHO, loss=0.0)
        closed = b * dp * h ** 2.5 / (12.0 * MU * 3.0 * np.pi / 8.0 * np.sqrt(2.0 * R))
        assert q == pytest.approx(closed, rel=0.01)


def test_the_leakage_is_finite_and_monotone_down_to_a_pointed_tip():
    """Lands from 0.5 mm to none (flanks of slope 1.2): the flow rises monotonically as the
    land shrinks and stays finite, bounded by the orifice of the gap area with the entrance
    and exit losses, ``b h0 sqrt(2 dp / (K rho))`` (the short-channel limit), while Table 6's
    flat law diverges as ``1 / L``."""
    b, dp = 20e-3, 200e5
    lands = np.array([0.5e-3, 0.2e-3, 0.1e-3, 0.03e-3, 0.01e-3, 1e-6, 0.0])
    q = np.array([tip_gap_flow(dp, 0.0, H0, *trapezoid(w, 1.2), b, 0.0, MU, RHO)
                  for w in lands])
    assert np.all(np.isfinite(q))
    assert np.all(np.diff(q) > 0.0)
    orifice = b * H0 * np.sqrt(2.0 * dp / (1.5 * RHO))
    assert q[-1] < orifice
    assert q[-1] > 0.5 * orifice           # inertia-dominated at a point at 200 bar
    table6 = gap_flow(dp, 0.0, H0, lands[-2], b, 0.0, MU)
    assert table6 > 50.0 * q[-1]


def test_couette_flow_is_exact_for_equal_pressures():
    """``Q = U b I_2 / (2 I_3)``: ``U h b / 2`` on a flat land, and for a symmetric wedge
    ``delta = c |s|`` down to ``D`` the closed form of ``I_2 / I_3``."""
    U, b = 15.0, 20e-3
    s, d = trapezoid(1e-3, 1e9)
    assert tip_gap_flow(5e5, 5e5, H0, s, d, b, U, MU, RHO) == pytest.approx(0.5 * U * H0 * b,
                                                                             rel=1e-9)
    c, D = 0.8, 3e-3
    s, d = trapezoid(0.0, c, depth=D)
    i2 = 2.0 / c * (1.0 / H0 - 1.0 / (H0 + D))
    i3 = 1.0 / c * (1.0 / H0 ** 2 - 1.0 / (H0 + D) ** 2)
    assert tip_gap_flow(5e5, 5e5, H0, s, d, b, U, MU, RHO) == pytest.approx(
        0.5 * U * b * i2 / i3, rel=1e-9)
    # and a sealed tip (no clearance) carries nothing
    assert tip_gap_flow(5e5, 0.0, 0.0, s, d, b, U, MU, RHO) == 0.0


def test_the_precomputed_law_is_the_direct_one_in_the_network_form():
    """:class:`TipGapLaw` on its clearance grid and ``conductance_flow`` with its inertia
    factor reproduce :func:`tip_gap_flow` (1e-4) from 1 to 200 um and in both directions."""
    s, d = trapezoid(0.2e-3, 1.3)
    law = TipGapLaw(s, d)
    b, U, dp = 15e-3, 12.0, np.array([-150e5, -3e5, 0.0, 2e5, 200e5])
    for h in (1e-6, 7e-6, 20e-6, 63e-6, 200e-6):
        G, Hc, X = law.coefficients(h)
        q = conductance_flow(dp, 0.0, G * b, 0.5 * U * Hc * b, MU, X, RHO)
        ref = tip_gap_flow(dp, 0.0, h, s, d, b, U, MU, RHO)
        np.testing.assert_allclose(q, ref, rtol=1e-4, atol=1e-4 * np.abs(ref).max())
    assert law.land == pytest.approx(0.2e-3)
    assert law.coefficients(0.0) == (0.0, 0.0, 0.0)


def test_the_helix_shortens_the_channel_by_cos_beta():
    """The flow crosses a helical tip normal to its helix: the channel is ``cos(beta_a)`` of
    the transverse one, so the conductance per unit width is ``1 / cos(beta_a)`` higher."""
    s, d = trapezoid(0.4e-3, 1.1)
    g0 = TipGapLaw(s, d).coefficients(H0)[0]
    g1 = TipGapLaw(s, d, cos_helix=np.cos(0.3)).coefficients(H0)[0]
    assert g1 / g0 == pytest.approx(1.0 / np.cos(0.3), rel=1e-4)


def test_a_table_of_the_older_format_asks_to_be_rebuilt(tmp_path):
    """A format-1 geometry table (written before the tooth outline was kept) loads, is refused
    by the outline law with the way out named, and still builds with Table 6's law."""
    import json

    from gearmodel.chambers.table import GeometryTable, involute_table
    from gearmodel.data.design_files import load_design
    from gearmodel.errors import InputError
    from gearmodel.network.builder import build_network
    from gearmodel.network.settings import LeakageSettings

    tab = involute_table(load_design("ref2-spur"), n_steps=44, outlines=False)
    tab.save(tmp_path / "new.npz")
    with np.load(tmp_path / "new.npz") as z:
        arrays = {k: z[k] for k in z.files if not k.startswith("tip_profile__")}
    meta = json.loads(str(arrays.pop("meta")))
    meta["format"] = 1
    np.savez(tmp_path / "old.npz", meta=json.dumps(meta), **arrays)
    table = GeometryTable.load(tmp_path / "old.npz")
    assert table.tip_profile == {}
    with pytest.raises(InputError, match="rebuild the table, or set leakage.radial_law: table6"):
        build_network(table, "VT", LeakageSettings())
    net = build_network(table, "VT", LeakageSettings(radial_law="table6"))
    assert net.g_inertia is None and any(n.startswith("RL_") for n in net.g_names)
    with pytest.raises(InputError, match="leakage.radial_law = 'flat': allowed"):
        LeakageSettings(radial_law="flat")


def test_a_new_table_keeps_its_tip_outline_through_save_and_load(tmp_path, design_data):
    from gearmodel.chambers.table import GeometryTable, involute_table
    from gearmodel.data.design_files import load_design

    tab = involute_table(load_design("ref2-spur"), n_steps=44, outlines=False)
    tab.save(tmp_path / "g.npz")
    back = GeometryTable.load(tmp_path / "g.npz")
    np.testing.assert_array_equal(back.tip_profile["s"], tab.tip_profile["s"])
    np.testing.assert_array_equal(back.tip_profile["delta"], tab.tip_profile["delta"])
