"""Moving gears (the micro-motion model, Sections 5.7-5.8): loads as matrices, correction springs,
casing contact, tip gaps; the CCHGP's split tooth spaces and rounded tips' orifices (Ref 3,
Table 4)."""

from __future__ import annotations

import dataclasses
from importlib import resources

import numpy as np
import pytest
import yaml

from gearmodel.chambers.revolution import chamber_areas
from gearmodel.chambers.table import cchgp_table, involute_table_from_chambers
from gearmodel.data.design_files import load_design
from gearmodel.errors import InputError
from gearmodel.mechanics.casing import CasingProfile
from gearmodel.mechanics.gear_loads import BEARINGS, gear_loads
from gearmodel.mechanics.micromotion import MechanicsSettings, MicroMotion, dual_flank_distance
from gearmodel.network.builder import build_network
from gearmodel.network.settings import LeakageSettings

OMEGA = 2000 * np.pi / 30
MU = 0.04


def _setup(name, casing_radius=19.32e-3, **settings):
    pair = load_design(name)
    transverse = chamber_areas(pair, n_steps=220, casing_radius=casing_radius / pair.module)
    table = involute_table_from_chambers(pair, transverse, outlines=False)
    lk = LeakageSettings()
    net = build_network(table, "VT", lk)
    mech = MicroMotion(table, net, MechanicsSettings(micromotion=True, **settings), pair, OMEGA,
                       MU, lk)
    return pair, table, net, mech


@pytest.fixture(scope="module", params=["ref2-spur", "ref2-helical"])
def case(request):
    return _setup(request.param)


def _nodes(net, rng, m):
    return 1e5 + 200e5 * rng.random((net.n_states + 2, m))


def test_centred_gears_have_the_networks_tip_conductances(case):
    pair, table, net, mech = case
    st = mech.state(table.phi, np.zeros((8, table.n_steps)))
    G, Cu, X = mech.conductances(st)
    rl = mech.rl.ravel()
    ref_g, ref_c = net.g_cond[:, rl], net.g_couette[:, rl]
    # the inertia factor of the entrance and exit losses depends on the gap alone
    np.testing.assert_allclose(X, net.g_inertia[:, rl], rtol=1e-9)
    if not table.rotation:
        # spur: every section is the transverse one, so the sealed fraction is the table's
        # (h^3 of 20 sections averaged, the tip angles by angle addition: round-off)
        np.testing.assert_allclose(G, ref_g, rtol=1e-11, atol=1e-12 * ref_g.max())
        np.testing.assert_allclose(Cu, ref_c, rtol=1e-11, atol=1e-12 * ref_c.max())
    else:
        # helical: 20 midpoint sections against the table's exact axial average of the
        # piecewise-linear sealing: the mean over a revolution agrees to the midpoint rule's
        # 1/n^2 (0.3 % of a tooth's mean conductance)
        np.testing.assert_allclose(G.mean(axis=0), ref_g.mean(axis=0), rtol=3e-3)
        assert np.max(np.abs(G - ref_g)) < 0.06 * ref_g.max()


def test_pressure_and_contact_loads_are_gear_loads_as_matrices(case):
    pair, table, net, mech = case
    rng = np.random.default_rng(3)
    # on the grid (between grid points the contact's share of the lines is interpolated,
    # which smooths the jump of a spur pair entering over one step)
    phi = table.phi[rng.integers(0, table.n_steps, 16)]
    P = _nodes(net, rng, phi.size)
    _assert_loads_are_gear_loads(table, net, mech, pair, phi, P)


def _assert_loads_are_gear_loads(table, net, mech, pair, phi, P):
    """The pressure and contact bearing loads of centred gears at node pressures ``P`` equal
    :func:`gear_loads` of the same control-area pressures; returns the loads."""
    out = mech.loads(mech.state(phi, np.zeros((8, phi.size))), P)
    names = ("V1", "V2", "V3", "V4") if table.family == "cchgp" else ("V1", "V2")
    pressures = {k: P[net.dc_slices[k]].T for k in names}
    pressures.update(inlet=P[0], outlet=P[1])
    ref = gear_loads(table, phi, pressures, pair, journal_length=mech.L)
    both = out["pressure"] + out["contact"]
    for b, name in enumerate(BEARINGS):
        scale = np.abs(ref.bearing_loads[name]).max()
        np.testing.assert_allclose(both[2 * b:2 * b + 2].T, ref.bearing_loads[name], rtol=0,
                                   atol=1e-9 * scale)
    return out


def test_dual_flank_springs_take_a_uniform_approach(case):
    pair, table, net, mech = case
    assert mech.dual_flank == pytest.approx(table.center_distance, abs=2e-6)
    d = 3e-6
    J = np.zeros((8, 1))
    J[[0, 2]] = d                 # driver towards the driven gear, both journals
    J[[4, 6]] = -d
    out = mech.loads(mech.state(np.zeros(1), J), np.full((net.n_states + 2, 1), 1e5))
    pen = mech.dual_flank - (table.center_distance - 2 * d)
    total = mech.k_mesh * table.width * pen                       # c' H (i_df - i)
    assert out["correction_force"].sum() == pytest.approx(total, rel=1e-9)
    corr = out["correction"]
    # the driver is pushed back (-x), the driven gear (+x), shared equally by the bearings
    assert corr[0] + corr[2] == pytest.approx(-total, rel=1e-9)
    assert corr[4] + corr[6] == pytest.approx(total, rel=1e-9)
    assert corr[0] == pytest.approx(corr[2], rel=1e-9)
    np.testing.assert_allclose(corr[1::2], 0.0, atol=1e-9 * total)


def test_a_tip_pushed_into_the_rigid_casing_is_pushed_back(case):
    pair, table, net, mech = case
    c = mech.rc - mech.ra
    d = 5e-6
    J = np.zeros((8, 1))
    J[[1, 3]] = -(c + d)          # gear 1 towards the inlet by more than the tip clearance
    phi = np.array([0.1])
    st = mech.state(phi, J, angles=True)
    # the tip gap of every section is the exact circle distance
    th = st["theta"][0][0]
    ex = np.hypot(mech.ra * np.cos(th), mech.ra * np.sin(th) - (c + d))
    np.testing.assert_allclose(st["gap"][0, 0], mech.rc - ex, rtol=0, atol=1e-15)
    out = mech.loads(st, np.full((net.n_states + 2, 1), 1e5))
    cut = np.maximum(-st["gap"][0, 0], 0.0) * st["seal"][0, 0]
    assert cut.max() > 0.5 * d
    fy = out["casing"][1] + out["casing"][3]
    fx = out["casing"][0] + out["casing"][2]
    # back towards the outlet, with the magnitude of the springs on the cut tips
    expected = mech.k_sec * np.sum(cut * -st["direction"][1][0, 0])
    assert fy[0] == pytest.approx(expected, rel=1e-9) and fy[0] > 0
    assert abs(fx[0]) < 0.5 * fy[0]
    assert out["casing_force"][0, 1] == 0.0          # gear 2 untouched


def test_the_tilted_axis_gives_each_section_its_own_gap():
    pair, table, net, mech = _setup("ref2-spur")
    c = mech.rc - mech.ra
    J = np.zeros((8, 1))
    J[3] = -0.8 * c               # gear 1's top journal towards the inlet, bottom centred
    st = mech.state(np.zeros(1), J, angles=True)
    k = int(np.argmin(np.sin(st["theta"][0][0, 0])))       # the tip nearest -y
    gaps = st["gap"][0, 0, :, k]
    assert np.all(np.diff(gaps) < 0)                      # closes towards the top face
    # the axis through the journals at z = -L/2 and z = H + L/2: y(z) = -0.8 c (z + L/2) / span
    span = table.width + 2 * mech.ljb
    s = -np.sin(st["theta"][0][0, 0, k])
    expected = c - 0.8 * c * s * (mech.z_sec + mech.ljb) / span
    np.testing.assert_allclose(gaps, expected, rtol=0, atol=2e-9)   # + |e_t|^2 / (2 r_a)


def test_bad_mechanics_inputs_name_the_field_and_range():
    for kwargs, field in (({"clearance": 0.0}, r"mechanics.journal.clearance_um = 0: allowed > 0"),
                          ({"clearance": -1e-6}, r"mechanics.journal.clearance_um = -1: allowed"),
                          ({"wear": True, "sections": 8}, "mechanics.sections"),
                          ({"metal_contact": 1.0}, "mechanics.metal_contact")):
        with pytest.raises(InputError, match=field):
            MechanicsSettings(micromotion=True, **kwargs)
    pair = load_design("ref2-spur")
    table = involute_table_from_chambers(pair, chamber_areas(pair, n_steps=220), outlines=False)
    with pytest.raises(InputError, match=r"mechanics.journal.length_mm = 40: allowed \(0, 30\] mm"):
        MechanicsSettings(micromotion=True, journal_length=40e-3).geometry(table)
    with pytest.raises(InputError, match=r"mechanics.journal.radius_mm = .*below the root radius"):
        MechanicsSettings(micromotion=True, journal_radius=table.root_radius).geometry(table)


def test_a_casing_file_of_another_design_is_refused(tmp_path):
    pair, table, net, mech = _setup("ref2-spur")
    other = load_design("gear1")
    t2 = involute_table_from_chambers(other, chamber_areas(other, n_steps=2 * other.teeth * 6),
                                      outlines=False)
    prof = CasingProfile.new(t2)
    path = tmp_path / "casing.npz"
    prof.save(path)
    back = CasingProfile.load(path)
    np.testing.assert_array_equal(back.depth, prof.depth)
    lk = LeakageSettings()
    with pytest.raises(InputError, match="mechanics.casing.profile: the casing file is for "
                                         "another design"):
        MicroMotion(table, net, MechanicsSettings(micromotion=True, casing=back), pair, OMEGA,
                    MU, lk)


def test_wear_keeps_the_envelope_of_the_cuts():
    pair, table, net, mech = _setup("ref2-spur", wear=True)
    assert not mech.rigid
    c = mech.rc - mech.ra
    d = 4e-6
    J = np.zeros((8, 1))
    J[[1, 3]] = -(c + d)
    phi = np.linspace(0, 2 * np.pi / table.teeth, 80)
    Js = np.repeat(J, phi.size, axis=1)
    grown = mech.record_wear(phi, Js)
    assert grown == pytest.approx(d, rel=2e-3)
    # a second pass over the same path cuts nothing more; the worn bore now just touches
    assert mech.record_wear(phi, Js) < 1e-15
    st = mech.state(phi, Js)
    sealed = st["seal"][0] > 0
    assert st["gap"][0][sealed].min() > -2e-8
    # the bore is deepest under the inlet (-y) and untouched on the outlet side
    depth = mech.casing.depth[0]
    th = mech.casing.theta
    assert th[np.argmax(depth[:, 0])] == pytest.approx(1.5 * np.pi, abs=0.2)
    assert depth[(th > 0.2) & (th < np.pi - 0.2)].max() == 0.0


def test_micromotion_is_refused_with_fixed_eccentricities():
    pair = load_design("ref2-spur")
    table = involute_table_from_chambers(pair, chamber_areas(pair, n_steps=220), outlines=False)
    lk = LeakageSettings(eccentricity1=(0.0, -1e-5))
    net = build_network(table, "VT", lk)
    with pytest.raises(InputError, match="eccentricity1_um"):
        MicroMotion(table, net, MechanicsSettings(micromotion=True), pair, OMEGA, MU, lk)
    assert dataclasses.is_dataclass(lk)


# -- the CCHGP (Ref 3, Table 4): split tooth spaces, rounded tips' orifices -------------
REF3 = yaml.safe_load((resources.files("gearmodel") / "data" / "designs" / "ref3.yaml").read_text())
N = REF3["teeth"]


@pytest.fixture(scope="module")
def cchgp():
    table = cchgp_table(N, np.radians(REF3["transverse_pressure_angle_deg"]),
                        REF3["transverse_module_mm"] * 1e-3, REF3["width_mm"] * 1e-3,
                        np.radians(REF3["helix_angle_deg"]), n_steps=160,
                        casing_radius=REF3["casing_radius_mm"] * 1e-3,
                        opening_angle=np.radians(REF3["casing_opening_start_deg"]))
    lk = LeakageSettings(radial_law="table6")       # Table 8's orifices at the tips
    net = build_network(table, "VT", lk)
    mech = MicroMotion(table, net, MechanicsSettings(micromotion=True, center_distances=1),
                       None, OMEGA, MU, lk)
    return table, net, mech


def test_cchgp_tips_with_the_outline_law_follow_the_moving_gap(cchgp):
    """The outline law (default): the centred CCHGP's tips have the network's conductances
    and Couette flows; a driver moved towards the inlet closes the tips there, whose
    conductance falls as the law's ratio at the smaller mean gap."""
    table = cchgp[0]
    lk = LeakageSettings()
    net = build_network(table, "VT", lk)
    mech = MicroMotion(table, net, MechanicsSettings(micromotion=True, center_distances=1),
                       None, OMEGA, MU, lk)
    assert mech.rl_orifices is None and len(mech.rl.ravel()) == 8 * N
    rl = mech.rl.ravel()
    st = mech.state(table.phi, np.zeros((8, table.n_steps)))
    G, Cu, X = mech.conductances(st, net.g_cond[:, rl], net.g_couette[:, rl])
    np.testing.assert_allclose(G, net.g_cond[:, rl], rtol=1e-10)
    np.testing.assert_allclose(Cu, net.g_couette[:, rl], rtol=1e-10)
    np.testing.assert_allclose(X, net.g_inertia[:, rl], rtol=1e-9)
    c = mech.rc - mech.ra
    J = np.zeros((8, 1))
    J[[1, 3]] = -0.6 * c
    st = mech.state(table.phi[:1], J)
    G1, _, _ = mech.conductances(st, net.g_cond[:1, rl], net.g_couette[:1, rl])
    ratio = G1 / np.where(net.g_cond[:1, rl] > 0, net.g_cond[:1, rl], np.inf)
    g0 = mech.law.coefficients(c)[0]
    lo = mech.law.coefficients(0.4 * c)[0] / g0         # a tip 0.6 c closer at most
    live = ratio[net.g_cond[:1, rl] > 0]
    assert live.min() < 0.9 and live.min() >= lo * (1 - 1e-9)


def test_cchgp_split_space_loads_are_gear_loads_as_matrices(cchgp):
    table, net, mech = cchgp
    rng = np.random.default_rng(7)
    phi = table.phi[rng.integers(0, table.n_steps, 12)]
    P = 1e5 + 200e5 * rng.random((net.n_states + 2, phi.size))
    out = _assert_loads_are_gear_loads(table, net, mech, None, phi, P)
    sl = net.dc_slices
    # the lower DCs carry load: with them at the inlet pressure the loads change
    P2 = P.copy()
    P2[sl["V3"]] = P2[sl["V4"]] = 1e5
    assert np.abs(mech.loads(mech.state(phi, np.zeros((8, phi.size))), P2)["pressure"]
                  - out["pressure"]).max() > 1.0


def test_cchgp_centred_tips_leak_through_the_networks_orifices(cchgp):
    table, net, mech = cchgp
    st = mech.state(table.phi, np.zeros((8, table.n_steps)))
    scale, dh = mech.orifice_gaps(st)
    ro = mech.rl_orifices
    assert len(ro) == 8 * N
    np.testing.assert_allclose(scale, 1.0, rtol=1e-12)
    # the network's modified orifice of Table 8: hydraulic diameter twice the tip gap
    np.testing.assert_allclose(dh, net.o_dh[:, ro], rtol=1e-12)


def test_an_eccentric_cchgp_takes_each_tips_sealed_mean_gap(cchgp):
    table, net, mech = cchgp
    c = mech.rc - mech.ra
    d = 0.6 * c
    J = np.zeros((8, 1))
    J[[1, 3]] = -d                # the driver towards the inlet (-y), both journals
    phi = np.array([0.37])
    st = mech.state(phi, J, angles=True)
    scale, dh = mech.orifice_gaps(st)
    # the exact distance from each section's tip point to the bore, weighted by its seal
    th = st["theta"][0][0]                                      # (s, N)
    gap = mech.rc - np.hypot(mech.ra * np.cos(th), mech.ra * np.sin(th) - d)
    w = st["seal"][0, 0]
    sealed = w.sum(axis=0) > 0
    assert sealed.sum() >= 2
    h = np.where(sealed, (w * gap).sum(axis=0) / np.where(sealed, w.sum(axis=0), 1.0), c)
    got = dh[0, :4 * N:4] / 2.0                                 # part j = 0 of each tooth
    np.testing.assert_allclose(got, h, rtol=0, atol=1e-15)
    np.testing.assert_allclose(scale[0, :4 * N].reshape(N, 4), np.repeat(h / c, 4).reshape(N, 4),
                               rtol=1e-12)
    # the tips under the inlet close, those under the outlet open; gear 2 keeps c
    assert got[sealed].min() < c < got[sealed].max()
    np.testing.assert_allclose(dh[0, 4 * N:], 2.0 * c, rtol=1e-12)


def test_a_cchgp_meets_its_partner_at_the_nominal_centre_distance(cchgp):
    table, net, mech = cchgp
    assert dual_flank_distance(None, table) == table.center_distance
    assert mech.dual_flank == table.center_distance
    with pytest.raises(InputError, match="mechanics.center_distances: a CCHGP keeps"):
        MicroMotion(table, net, MechanicsSettings(micromotion=True), None, OMEGA, MU,
                    LeakageSettings(), others=[(table, net)])
