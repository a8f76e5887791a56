"""Geometry tables at several centre distances, blended at the journals' one (the micro-motion
model, :mod:`gearmodel.mechanics.centre`)."""

from __future__ import annotations

import numpy as np
import pytest

from gearmodel.chambers.revolution import chamber_areas
from gearmodel.chambers.table import involute_table_from_chambers
from gearmodel.data.design_files import load_design
from gearmodel.errors import InputError
from gearmodel.mechanics.centre import CentreBlend, centre_distances, stack_networks
from gearmodel.network.builder import build_network
from gearmodel.network.settings import PortSettings


@pytest.fixture(scope="module")
def two():
    pair = load_design("ref2-spur")
    tables, nets = [], []
    ports = None
    for a in (31.79e-3, 31.89e-3):
        t = involute_table_from_chambers(
            pair, chamber_areas(pair, n_steps=220, center_distance=a / pair.module),
            outlines=False)
        ports = ports or PortSettings(**PortSettings().resolved(t))
        tables.append(t)
        nets.append(build_network(t, "VT", ports=ports))
    return tables, nets


def test_the_ends_are_the_tables_and_between_is_linear(two):
    tables, nets = two
    blend = CentreBlend([t.center_distance for t in tables], nets)
    phi = np.array([0.1, 1.3, 2.9, 4.4])
    parts = blend.stacked.at(phi)
    for k, net in enumerate(nets):
        a = np.full(phi.size, tables[k].center_distance)
        got, _ = blend.blend(parts, a)
        ref = net.at(phi)
        for g, r in zip(got, ref):
            np.testing.assert_allclose(g, r, rtol=0, atol=1e-12 * max(np.abs(r).max(), 1e-30))
    a = np.full(phi.size, 31.84e-3)
    got, dvda = blend.blend(parts, a)
    v0, v1 = nets[0].at(phi)[0], nets[1].at(phi)[0]
    np.testing.assert_allclose(got[0], 0.5 * (v0 + v1), rtol=1e-12)
    np.testing.assert_allclose(dvda, (v1 - v0) / 0.1e-3, rtol=1e-9)
    # held at the ends outside the range, where the centre distance no longer moves them
    got, dvda = blend.blend(parts, np.full(phi.size, 31.70e-3))
    np.testing.assert_allclose(got[0], v0, rtol=1e-12)
    assert not np.any(dvda)
    # the chamber volumes grow with the centre distance (the tooth spaces open at the mesh)
    assert np.max(v1[:, 3:] - v0[:, 3:]) > 0.0


def test_the_range_and_a_foreign_network_are_checked(two):
    tables, nets = two
    d = centre_distances(31.79e-3, 31.79e-3, 50e-6, 3)
    np.testing.assert_allclose(d, [31.79e-3, 31.84e-3, 31.89e-3])
    d = centre_distances(32.0e-3, 31.79e-3, 50e-6, 2)       # backlash: -2 C to +2 C
    np.testing.assert_allclose(d, [31.9e-3, 32.1e-3])
    other = build_network(tables[0], "RT")
    with pytest.raises(InputError, match="another network"):
        stack_networks([nets[0], other])
