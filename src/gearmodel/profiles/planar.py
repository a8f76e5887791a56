"""Plane rotations shared by the profile and outline modules."""

from __future__ import annotations

import numpy as np


def rotation_matrix(angle):
    """2x2 counter-clockwise rotation by ``angle`` [rad]."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s], [s, c]])


def rotate(points, angle):
    """Points ``(n, 2)`` rotated counter-clockwise about the origin by ``angle`` [rad]."""
    return np.asarray(points, dtype=float) @ rotation_matrix(angle).T


def repeat_teeth(tooth, teeth):
    """Copies of one tooth (``(n, 2)``, centreline on +y) rotated clockwise by multiples of
    ``2 pi / z`` and chained into one point array (the gear outline, clockwise)."""
    z = int(teeth)
    return np.concatenate([rotate(tooth, -2.0 * np.pi * k / z) for k in range(z)])
