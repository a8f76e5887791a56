"""Helical gears: the rotation of the transverse sections over the face width (Section 2.4,
Eq 60)."""

from __future__ import annotations

import numpy as np


def helix_rotation(width, helix_angle, teeth, transverse_module):
    """Total helix rotation ``Theta = 2 pi H tan(beta_p) / (N m_t pi)`` [rad] (Eq 60).

    Notes
    -----
    Eq 60 writes ``m_r``; it is the transverse module ``m_t`` (ERRATA E28).
    """
    return 2.0 * width * np.tan(helix_angle) / (teeth * transverse_module)
