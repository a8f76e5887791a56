"""Relief grooves of helical pumps (Figure 102): with the spur pattern on both plates a tooth
space reaches the suction groove at its bottom face while its top face still sees the delivery
groove; the helical layout hands the space from one plate's groove to the other's at the
minimum of its volume."""

import dataclasses

import numpy as np

from gearmodel import grooves as gr
from gearmodel.chambers.revolution import chamber_areas
from gearmodel.chambers.table import involute_table_from_chambers
from gearmodel.data.design_files import load_design


def test_helical_layout_never_joins_both_ports():
    p = dataclasses.replace(load_design("ref2-helical"), center_distance=31.79e-3)
    t = involute_table_from_chambers(p, chamber_areas(p, n_steps=220,
                                                      casing_radius=19.36 / 2.89))
    spur = gr.lateral_openings(t, gr.section44_layout(p, eta=0.0))
    hel = gr.lateral_openings(t, gr.helical_section44_layout(p, t.rotation, eta=0.0))
    # the spur pattern opens a space to both grooves at once (the short circuit); the helical
    # plates switch at the mid section's minimum, where only the interpolation of the
    # overlap curves at the shifted faces leaves a sliver (measured 1.7e-4 of the largest
    # opening, at the switching step only)
    big = max(spur.HG1.max(), hel.HG1.max())
    assert np.minimum(spur.HG1, spur.LG1).max() > 0.1 * big
    assert np.minimum(hel.HG1, hel.LG1).max() < 1e-3 * big
    assert np.minimum(hel.HG2, hel.LG2).max() < 1e-3 * big
    # every space still reaches both grooves over a revolution (delivery and filling)
    assert np.all(hel.HG1.max(axis=0) > 0.0) and np.all(hel.LG1.max(axis=0) > 0.0)
    # the spur limit: Theta = 0 gives the spur layout
    zero = gr.helical_section44_layout(p, 0.0, eta=0.0)
    ref = gr.section44_layout(p, eta=0.0)
    assert zero.delivery_top.equals(ref.delivery_top)
    assert zero.suction_bottom.equals(ref.suction_bottom)
