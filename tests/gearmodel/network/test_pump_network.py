"""The lumped network of a pump (Tables 5-8) against the geometry it is built from: the
connections of every tooth space, the backflow groove HS, the closed-form leakage gaps and
the VT/RT circuit nodes."""

import numpy as np
import pytest

from gearmodel.chambers.revolution import chamber_areas
from gearmodel.chambers.table import involute_table_from_chambers
from gearmodel.data.design_files import load_design
from gearmodel.network.builder import build_network
from gearmodel.network.settings import LeakageSettings


@pytest.fixture(scope="module")
def table():
    p = load_design("ref2-spur")
    return p, involute_table_from_chambers(p, chamber_areas(p, n_steps=110,
                                                            casing_radius=19.36 / 2.89))


def test_connections_of_every_space(table):
    """Table 5: each gear-1 space has HV1, LV1, FG (to its paired gear-2 space) and CL (to the
    gear-2 space of pair k - 1), with the opening areas of the table."""
    p, t = table
    net = build_network(t, "VT", LeakageSettings(enabled=False))
    z = t.teeth
    names = net.o_names
    for k in (0, 5):
        j = names.index(f"CL_{k}")
        assert net.o_up[j] == net.dc_slices["V1"].start + k
        assert net.o_dn[j] == net.dc_slices["V2"].start + (k - 1) % z
        np.testing.assert_array_equal(net.o_area[:, j], t.openings["CL"][:, k])
        j = names.index(f"FG_{k}")
        np.testing.assert_allclose(net.o_area[:, j], t.extras["fg"][:, k] * p.module * p.width)
    assert len(net.g_up) == 0 and net.restriction is None


def test_backflow_groove_joins_neighbouring_spaces(table):
    """Table 6, HS: a backflow opening between space k and k + 1 of one gear."""
    _, t = table
    hs = np.zeros((t.n_steps, t.teeth))
    hs[10:20, 3] = 1e-6
    net = build_network(t, "VT", LeakageSettings(enabled=False), grooves={"HS1": hs})
    j = net.o_names.index("HS1_3")
    v1 = net.dc_slices["V1"].start
    assert (net.o_up[j], net.o_dn[j]) == (v1 + 4, v1 + 3)
    np.testing.assert_array_equal(net.o_area[:, j], hs[:, 3])
    assert not any(n.startswith("HS2") for n in net.o_names)


def test_leakage_gaps_closed_form(table):
    """Tables 6: the lateral-leakage conductance h^3 b / (12 L) with b = r_a - r_r per face and
    L the tooth thickness on the pitch circle; the journal drain per face h^3 s / (12 (r_r -
    r_shaft)); RL only while the tip is on the casing-sealed arc."""
    _, t = table
    s = LeakageSettings(lateral_gap=20e-6, shaft_radius=0.01)
    net = build_network(t, "RT", s)
    i = net.g_names.index(next(n for n in net.g_names if n.startswith("LL_top")))
    ll = 20e-6 ** 3 * (t.outer_radius - t.root_radius) / (12 * t.tooth_thickness_pitch)
    np.testing.assert_allclose(net.g_cond[:, i], ll, rtol=1e-12)
    i = net.g_names.index(next(n for n in net.g_names if n.startswith("DL_top")))
    dl = 20e-6 ** 3 * t.tooth_thickness_pitch / (12 * (t.root_radius - 0.01))
    np.testing.assert_allclose(net.g_cond[:, i], dl, rtol=1e-12)
    rl = [j for j, n in enumerate(net.g_names) if n.startswith("RL_V1")]
    assert len(rl) == t.teeth
    assert np.all((net.g_cond[:, rl] > 0) == (t.tip1 > 0))
    assert net.restriction is not None and len(net.drains) == 4 * t.teeth


def test_monotone_area_interpolation_closed_forms():
    """The orifice areas' monotone cubic (PCHIP) slopes: exact for linear runs, zero where a
    closed orifice touches zero (no negative area, a closed cell stays closed), and on a
    quadratic onset (a corner entering a groove, A = (phi - phi_0)^2) a quarter step after
    the onset within 60 % of the true area where the chord is 4x too large (the closed form
    on the 726-step grid of Ref 2 spur: 0.0186 chord against 0.0039 mm^2)."""
    from gearmodel.network.network import monotone_slopes

    n = 64
    x = np.arange(n, dtype=float)
    onset = np.where(x > 20, (x - 20) ** 2, 0.0)
    onset[40:] = onset[39]                          # then constant
    f = np.column_stack([np.minimum(x, 30.0), onset, np.zeros(n)])
    s = monotone_slopes(f)
    np.testing.assert_allclose(s[1:29, 0], 1.0)     # linear run: the chord
    assert s[20, 1] == 0.0 and s[0, 2] == 0.0 and np.all(s[:, 2] == 0.0)

    def hermite(i, w, col):
        a0, a1, d0, d1 = f[i, col], f[(i + 1) % n, col], s[i, col], s[(i + 1) % n, col]
        return ((2 * w**3 - 3 * w**2 + 1) * a0 + (w**3 - 2 * w**2 + w) * d0
                + (-2 * w**3 + 3 * w**2) * a1 + (w**3 - w**2) * d1)

    w = np.linspace(0.0, 1.0, 11)
    assert np.all(hermite(10, w, 1) == 0.0)         # closed cell
    chord, cubic, true = 0.25 * f[21, 1], hermite(20, 0.25, 1), 0.25 ** 2
    assert chord == pytest.approx(4.0 * true)
    assert abs(cubic - true) < 0.6 * true
    for i in range(n):                             # stays between the node values
        v = hermite(i, w, 1)
        lo, hi = sorted((f[i, 1], f[(i + 1) % n, 1]))
        assert np.all(v >= lo - 1e-12) and np.all(v <= hi + 1e-12)


def test_opening_ramps_reproduce_a_kinked_onset_and_closing():
    """Closed form: orifices that open like ``(x - x0)^a`` from a phase inside a grid cell
    (a = 1: a tip corner passing an edge; a = 2: a corner entering a groove; 1.5) and close
    alike are located to the cell fraction, with the power, by the three open nodes, so the
    law inside those cells is the exact area."""
    from gearmodel.network.network import opening_ramps

    n = 60
    x = np.arange(n, dtype=float)
    for a, x0, x1 in ((1.0, 10.37, 31.62), (2.0, 10.0, 31.9), (1.5, 10.2, 31.3)):
        f = np.clip(np.minimum(x - x0, x1 - x), 0.0, None) ** a
        on, off, p_on, p_off = opening_ramps(f[:, None])
        i_on = int(np.floor(x0))
        i_off = int(np.ceil(x1)) - 1
        assert np.nonzero(~np.isnan(on[:, 0]))[0].tolist() == [i_on]
        assert np.nonzero(~np.isnan(off[:, 0]))[0].tolist() == [i_off]
        assert on[i_on, 0] == pytest.approx(x0 - i_on, abs=1e-9)
        assert off[i_off, 0] == pytest.approx(x1 - i_off, abs=1e-9)
        assert p_on[i_on, 0] == pytest.approx(a, abs=1e-9)
        assert p_off[i_off, 0] == pytest.approx(a, abs=1e-9)


def test_switch_cells_mark_jumps_only():
    """An orifice that jumps inside a cell where an end node switches takes the switch's
    fraction; one that changes smoothly there, and boundary nodes, do not."""
    from gearmodel.network.network import switch_cells

    n = 40
    x = np.arange(n, dtype=float)
    jump = 1.0 + 0.01 * x + np.where(x > 12, 5.0, 0.0)     # jumps between nodes 12 and 13
    smooth = 1.0 + 0.01 * x
    area = np.column_stack([jump, smooth])
    node_switch = np.full((n, 4), np.nan)
    node_switch[12, 3] = 0.4                                 # node 3 switches in cell 12
    ws = switch_cells(area, node_switch, np.array([3, 3]), np.array([5, 1]))
    assert np.nonzero(~np.isnan(ws[:, 0]))[0].tolist() == [12]
    assert ws[12, 0] == pytest.approx(0.4)
    assert np.all(np.isnan(ws[:, 1]))


def test_a_cchgp_space_moving_whole_to_its_partner_dc_keeps_its_fluid(design_data):
    """Half a revolution from the mesh a CCHGP space with no sealing surface changes from its
    lower to its upper DC inside one cell (the booking of ``helical_volumes``). The network
    moves its fluid with it: both DCs follow the chord, the receiver takes the donor's
    density, and the mass in the pump changes only by the port flows (a conservation law
    checked on the right-hand side inside the cell: before, the cell squeezed the donor and
    Ref 3 lost 69 % of its inlet mass per revolution with the leakage off)."""
    from gearmodel.chambers.table import cchgp_table
    from gearmodel.fluid import get_fluid
    from gearmodel.fluid.table import TabulatedFluid
    from gearmodel.simulation.model import _Model, _node_masses
    from gearmodel.simulation.options import OperatingPoint, SimulationOptions

    d = design_data("ref3")
    z = d["teeth"]
    t = cchgp_table(z, np.radians(d["transverse_pressure_angle_deg"]),
                    d["transverse_module_mm"] * 1e-3, d["width_mm"] * 1e-3,
                    np.radians(d["helix_angle_deg"]), n_steps=80,
                    casing_radius=d["casing_radius_mm"] * 1e-3,
                    opening_angle=np.radians(d["casing_opening_start_deg"]))
    net = build_network(t, leakage=LeakageSettings(enabled=False))
    recv = np.argwhere(net.flip >= 0)
    assert len(recv) == 2 * z                        # each space of both gears, once a turn
    i, r = recv[0]
    donor = int(net.flip[i, r])
    assert net.flip[i, donor] == -2
    h = 2 * np.pi / t.n_steps
    phi = (i + np.array([0.1, 0.5, 0.9])) * h
    vol, rate, *_, R, Rport, _ = net.at(phi)
    total = net.volume[i, r] + net.volume[i, donor]
    np.testing.assert_allclose(vol[:, r] + vol[:, donor], total, rtol=1e-12)
    np.testing.assert_allclose(rate[:, r], (net.volume[i + 1, r] - net.volume[i, r]) / h,
                               rtol=1e-12)
    np.testing.assert_allclose(R[:, r], rate[:, r], rtol=0)
    assert np.all(Rport[:, r] == donor)
    # the right-hand side inside the cell conserves the mass
    op = OperatingPoint.from_delta_p(2000.0, 100.0)
    props = TabulatedFluid(get_fluid("iso-vg46-table11"))
    model = _Model(net, props, op, SimulationOptions(), (op.inlet_pressure, op.outlet_pressure))
    assert model.density_form                        # the CCHGP parts empty
    S = net.n_states
    rng = np.random.default_rng(0)
    p = op.inlet_pressure + rng.uniform(0.0, 1.0, S) * op.delta_p
    tt = phi[1] / op.omega
    y = np.concatenate([model.states_from_pressures(tt, p), np.zeros(_Model.N_MASS)])
    f = model(tt, y)
    eps = 1e-9 / op.omega
    dm = (_node_masses(model, tt + eps, y[:S] + eps * f[:S])
          - _node_masses(model, tt - eps, y[:S] - eps * f[:S])).sum() / (2 * eps)
    ports = f[S] - f[S + 1]                          # inlet in minus outlet out [kg/s]
    assert abs(dm - ports) <= 1e-6 * abs(model.op.omega * R[1, r] * props.density(p[donor]))


def test_cchgp_spaces_are_pitch_shifted_copies(design_data):
    """Every space of a Ref 3 gear is its neighbour one pitch later, in each of the four DC
    clusters: the booking of a space with no sealing surface breaks the half-revolution tie
    alike for all spaces (with plain rounding the grid nodes on the tie went to the upper DC
    for spaces 0-2 of gear 1 and to the lower DC for the others at 160 steps)."""
    from gearmodel.chambers.table import cchgp_table

    d = design_data("ref3")
    z = d["teeth"]
    n = 160
    t = cchgp_table(z, np.radians(d["transverse_pressure_angle_deg"]),
                    d["transverse_module_mm"] * 1e-3, d["width_mm"] * 1e-3,
                    np.radians(d["helix_angle_deg"]), n_steps=n,
                    casing_radius=d["casing_radius_mm"] * 1e-3,
                    opening_angle=np.radians(d["casing_opening_start_deg"]))
    for name in ("V1", "V2", "V3", "V4"):
        V = t.volumes[name]
        for k in range(z):
            np.testing.assert_allclose(V[:, (k + 1) % z], np.roll(V[:, k], -(n // z)),
                                       rtol=0, atol=1e-12 * V.max(), err_msg=f"{name} {k}")
