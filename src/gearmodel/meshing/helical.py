"""Helical involute gears: normal/transverse conversions, the helix contact ratio and the helix
angle of a given rotation (Section 2.4; the rotation itself, Eq 60, is
:func:`gearmodel.profiles.helical.helix_rotation`)."""

from __future__ import annotations

import numpy as np


def transverse_pressure_angle(normal_pressure_angle, helix_angle):
    """``tan(alpha_t) = tan(alpha_n) / cos(beta_p)`` [rad] (Eq 58, ERRATA E28: cos(beta_p))."""
    return np.arctan(np.tan(normal_pressure_angle) / np.cos(helix_angle))


def normal_pressure_angle(transverse_pressure_angle, helix_angle):
    """Inverse of Eq 58: ``tan(alpha_n) = tan(alpha_t) cos(beta_p)`` [rad]."""
    return np.arctan(np.tan(transverse_pressure_angle) * np.cos(helix_angle))


def transverse_module(normal_module, helix_angle):
    """``m_t = m_n / cos(beta_p)`` (Eq 59)."""
    return normal_module / np.cos(helix_angle)


def normal_module(transverse_module, helix_angle):
    """``m_n = m_t cos(beta_p)`` (Eq 59)."""
    return transverse_module * np.cos(helix_angle)


def transverse_profile_shift(normal_shift, helix_angle):
    """``x_t = x_n cos(beta_p)`` (Eq 63; the offset ``e`` is invariant, E28: m_m is m_n)."""
    return normal_shift * np.cos(helix_angle)


def helix_contact_ratio(rotation, teeth):
    """``CR_helix = Theta / (2 pi / N)`` (Eq 61)."""
    return rotation * teeth / (2.0 * np.pi)


def helix_angle_for_rotation(rotation, width, teeth, transverse_module):
    """Pitch helix angle that gives the helix rotation ``Theta`` (inverse of Eq 60) [rad]."""
    return np.arctan(rotation * teeth * transverse_module / (2.0 * width))
