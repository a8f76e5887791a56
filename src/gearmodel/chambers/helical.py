"""Helical involute pumps from the transverse chamber model (Section 3.3.1, Eqs 71-75).

A helical tooth space is the spur tooth space twisted by the helix: the section at axial
position ``z`` is the transverse geometry at the gear rotation ``phi + Theta (1/2 - z/H)``
(Eqs 71, 73), so every volume is the axial integral of the transverse area curve over a
window of width ``Theta`` centred on the reference (middle) section (Eqs 72, 74, 75). Volumes
here are per unit width (the axial mean of the area), so flows keep the normalisation
``Q/(m^2 b omega)`` of the spur model.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from gearmodel.hydraulics.openings import (
    helical_opening_area,
    helical_opening_perimeter,
    hydraulic_diameter,
)


def axial_average(values, phi, rotation):
    """``(1/Theta) int_{phi - Theta/2}^{phi + Theta/2} A(phi') dphi'`` of a periodic curve (Eq 72).

    Parameters
    ----------
    values : ndarray, shape (n,) or (n, k)
        Area curve(s) sampled at the uniform angles ``phi`` over one revolution.
    phi : ndarray, shape (n,)
        Uniform grid of one revolution (``phi[0] + 2 pi`` not included).
    rotation : float
        Total helix rotation ``Theta`` [rad] (Eq 60); 0 returns the values unchanged.

    Notes
    -----
    The integral is exact for the piecewise-linear interpolant of the samples: the periodic
    antiderivative is built with the trapezoidal rule and differenced at the window ends.
    """
    a = np.asarray(values, dtype=float)
    if rotation == 0.0:
        return a.copy()
    flat = a.reshape(len(phi), -1)
    h = 2.0 * np.pi / len(phi)
    ext = np.vstack([flat, flat[:1]])                        # close the period
    cum = np.vstack([np.zeros((1, flat.shape[1])),
                     np.cumsum(0.5 * (ext[1:] + ext[:-1]) * h, axis=0)])
    grid = np.append(phi, phi[0] + 2.0 * np.pi)
    total = cum[-1]

    def antiderivative(x):
        turns = np.floor((x - phi[0]) / (2.0 * np.pi))
        xr = x - turns * 2.0 * np.pi
        out = np.empty((len(x), flat.shape[1]))
        for k in range(flat.shape[1]):
            out[:, k] = np.interp(xr, grid, cum[:, k]) + turns * total[k]
        return out

    avg = (antiderivative(phi + 0.5 * rotation) - antiderivative(phi - 0.5 * rotation)) / rotation
    return avg.reshape(a.shape)


def helical_result(result, rotation):
    """A :class:`gearmodel.chambers.results.ChamberResult` of the helical pair with helix rotation
    ``Theta``: tooth-space volumes (Eq 74), variable volumes (Eq 75), the mid-section
    segment lengths averaged over the face (used only to tell single from dual flank) and the
    fluid-dynamic openings of Table 5 as face means of the Figure 57 lengths.

    Notes
    -----
    Table 5 gives ``HV1_i(phi) = int_0^H hvd(phi_z) dz`` (likewise LV, FG, CL) with the section
    at ``z`` at the rotation ``phi_z = phi + Theta (1/2 - z/H)`` (Eq 73), i.e. ``H`` times the
    axial average of Eq 72 applied to the opening length: the returned ``hv1 .. cl`` are these
    face means (module units; multiply by ``m`` and ``H`` for the opening areas in m^2).
    """
    phi = result.phi
    mid = np.nan_to_num(result.mid, nan=0.0)
    openings = {}
    for name in ("hv1", "lv1", "hv2", "lv2", "fg", "cl"):
        val = getattr(result, name)
        if val is not None:
            openings[name] = axial_average(val, phi, rotation)
    return dataclasses.replace(
        result,
        area1=axial_average(result.area1, phi, rotation),
        area2=axial_average(result.area2, phi, rotation),
        var_in=axial_average(result.var_in, phi, rotation),
        var_out=axial_average(result.var_out, phi, rotation),
        mid=axial_average(mid, phi, rotation), **openings)


def _periodic_interp(x, grid, values):
    """Columns of ``values`` (n, N) on the uniform periodic ``grid`` at angles ``x``
    (shape (M, N, ...): column ``k`` of ``values`` along axis 1)."""
    n = len(grid)
    u = np.mod(x - grid[0], 2.0 * np.pi) * (n / (2.0 * np.pi))
    i0 = np.floor(u).astype(int) % n
    w = u - np.floor(u)
    cols = np.arange(values.shape[1]).reshape((1, -1) + (1,) * (x.ndim - 2))
    return values[i0, cols] * (1.0 - w) + values[(i0 + 1) % n, cols] * w


def helical_hydraulic_diameters(lengths, phi, rotation, module, width, n_z=17):
    """Hydraulic diameters of helical radial openings (Eqs 194-198) [m], (n, N).

    Parameters
    ----------
    lengths : ndarray (n, N)
        Transverse opening length ``s(phi)`` of a Figure 57 segment [module units].
    phi : ndarray (n,)
        Uniform grid [rad].
    rotation : float
        Helix rotation ``Theta`` [rad] (0: spur, a rectangular slot).
    module, width : float
        [m].
    n_z : int
        Axial sections across the face.

    Notes
    -----
    The opening at height ``z`` is the transverse one at ``phi + Theta (1/2 - z/H)``
    (Eq 197); its area is ``int s dz`` and its perimeter (Eq 195) the two delimiting segment
    lengths plus the two side curves, taken over the open part of the face only (Figure
    112). The side curves of Eq 198 need the radial drift ``dr/dz`` of the segment end points,
    which the partition lengths do not carry; it is neglected, so a side is the open axial
    length (exact for spur gears, where ``D_h = 2 s H / (s + H)``).
    """
    if rotation == 0.0:
        # a rectangular slot: the area s H and the perimeter 2 (s + H) of every section
        s = np.maximum(np.asarray(lengths, dtype=float), 0.0) * module
        return hydraulic_diameter(s * width, 2.0 * (s + width))
    z = np.linspace(0.0, width, n_z)
    x = phi[:, None, None] + rotation * (0.5 - z[None, None, :] / width)   # (n, 1, nz)
    x = np.broadcast_to(x, (len(phi), lengths.shape[1], n_z))
    s = _periodic_interp(x, phi, lengths) * module                          # (n, N, nz)
    flat = np.zeros(s.shape + (1,))
    area = helical_opening_area(z, s)
    perimeter = helical_opening_perimeter(z, flat, flat, segment_length=s)
    return hydraulic_diameter(area, perimeter)
