"""Tooth tips in the casing bore of moving gears: sealing angles, axial sections and the worn
casing of a break-in (Sections 5.6, 5.8.4; Figures 109, 131). The tip angles are
:func:`gearmodel.chambers.table.tip_angles`; the gaps themselves are taken in
:meth:`gearmodel.mechanics.micromotion.MicroMotion.state`.

Frame: the pump frame of :mod:`gearmodel.mechanics.gear_loads`, each gear's bore centred at
its nominal centre. A tooth tip's *pump angle* ``theta`` is its polar angle from ``+x`` at its
own gear centre (counter-clockwise positive, both gears). The transverse section at the axial
position ``z`` of a helical pair is the section at the driver rotation
``phi + Theta (1/2 - z/H)`` (:mod:`gearmodel.chambers.helical`). SI units and radians.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gearmodel.errors import InputError

__all__ = ["CasingProfile", "sealing_angle", "section_positions"]


def section_positions(face_width, n_sections):
    """Axial positions [m] of ``n_sections`` equal slices of the face (their midpoints)."""
    n = int(n_sections)
    return (np.arange(n) + 0.5) * float(face_width) / n


def sealing_angle(theta, gear):
    """The angle :func:`gearmodel.chambers.table.tip_sealing` takes (from the line of centres
    towards the other gear, upwards positive) of a pump angle ``theta`` of gear 0 or 1."""
    return np.asarray(theta, dtype=float) if gear == 0 else np.pi - np.asarray(theta, dtype=float)


@dataclass
class CasingProfile:
    """Worn casing bores of both gears: the wear depth at bore angles and axial sections.

    Attributes
    ----------
    theta : ndarray (n_theta,)
        Uniform bore angles on ``[0, 2 pi)`` [rad].
    z : ndarray (n_z,)
        Axial sections [m] (slice midpoints, :func:`section_positions`).
    depth : ndarray (2, n_theta, n_z)
        Wear depth [m] >= 0 of gear 1's and gear 2's bore.
    design : dict
        What the profile belongs to: ``teeth``, ``module``, ``width``, ``tip_radius``,
        ``casing_radius`` [m] (compared by :meth:`check`).
    """

    theta: np.ndarray
    z: np.ndarray
    depth: np.ndarray
    design: dict

    @classmethod
    def new(cls, table, n_sections=20, n_theta=1440):
        """An unworn profile of ``table``'s pump (at least 20 axial sections, Section 5.8.4)."""
        if int(n_sections) < 1 or int(n_theta) < 8:
            raise InputError(f"casing sections = {n_sections}, bore angles = {n_theta}: allowed "
                             ">= 1 and >= 8")
        return cls(np.arange(int(n_theta)) * 2.0 * np.pi / int(n_theta),
                   section_positions(table.width, n_sections),
                   np.zeros((2, int(n_theta), int(n_sections))), design_of(table))

    def depth_at(self, gear, bore_angle, section):
        """Wear depth [m] of ``gear``'s bore at ``bore_angle`` (linear, periodic) in the axial
        section index ``section`` (broadcast)."""
        n = len(self.theta)
        x = np.mod(np.asarray(bore_angle, dtype=float), 2.0 * np.pi) * (n / (2.0 * np.pi))
        i0 = np.floor(x).astype(int) % n
        w = x - np.floor(x)
        d = self.depth[gear]
        s = np.broadcast_to(section, i0.shape)
        return (1.0 - w) * d[i0, s] + w * d[(i0 + 1) % n, s]

    def record(self, gear, bore_angle, section, cut):
        """Deepen ``gear``'s bore to the cuts ``cut`` [m] (> 0: the tip went that far past
        the unworn bore) at ``bore_angle``: the casing keeps the envelope of every cut.

        Both bore angles of the grid around a cut are deepened to it, so that the linear
        :meth:`depth_at` is at least every recorded cut (a tip never sits deeper than the
        bore it wore) and no grid angle between two cuts less than two grid steps apart
        stays unworn; the envelope is thereby widened by at most one grid step (0.25 deg,
        about 0.1 um of depth on the inlet flank of Ref 2's wear).
        """
        n = len(self.theta)
        cut = np.asarray(cut, dtype=float)
        keep = cut > 0.0
        if not np.any(keep):
            return
        x = np.mod(np.asarray(bore_angle)[keep], 2.0 * np.pi) * (n / (2.0 * np.pi))
        s = np.broadcast_to(section, cut.shape)[keep]
        i0 = np.floor(x).astype(int) % n
        for i in (i0, (i0 + 1) % n):
            np.maximum.at(self.depth[gear], (i, s), cut[keep] + 0.0)

    def check(self, table):
        """Refuse a profile of another design (``InputError`` naming what differs)."""
        mine = design_of(table)
        for key, value in mine.items():
            other = self.design.get(key)
            if other is None or not np.isclose(float(other), float(value), rtol=1e-9, atol=1e-12):
                raise InputError(f"mechanics.casing.profile: the casing file is for another "
                                 f"design ({key} = {other} in the file, {value} here; allowed: "
                                 "a casing.npz written by a wear run of this design)")
        if len(self.z) < 1 or self.depth.shape != (2, len(self.theta), len(self.z)):
            raise InputError("mechanics.casing.profile: the casing file's depth array does not "
                             "match its bore angles and sections")

    def save(self, path):
        """Write the profile as one NPZ file (the caller writes atomically)."""
        import json

        with open(path, "wb") as fh:          # a file object: savez keeps the caller's name
            np.savez(fh, theta=self.theta, z=self.z, depth=self.depth,
                     meta=np.array(json.dumps({"format": 1, **self.design})))

    @classmethod
    def load(cls, path):
        """Read a profile written by :meth:`save`."""
        import json

        try:
            with np.load(path, allow_pickle=False) as f:
                meta = json.loads(str(f["meta"]))
                theta, z, depth = f["theta"], f["z"], f["depth"]
        except (OSError, KeyError, ValueError) as exc:
            raise InputError(f"mechanics.casing.profile: '{path}' is not a casing file written "
                             f"by a wear run ({exc})") from None
        meta.pop("format", None)
        if np.any(~np.isfinite(depth)) or np.any(depth < 0.0):
            raise InputError(f"mechanics.casing.profile: '{path}' has negative or non-finite "
                             "wear depths (allowed >= 0 m)")
        return cls(np.asarray(theta, dtype=float), np.asarray(z, dtype=float),
                   np.asarray(depth, dtype=float), meta)


def design_of(table):
    """The identity of a pump a casing profile belongs to (compared on reading it back)."""
    return {"teeth": int(table.teeth), "module": float(table.module),
            "width": float(table.width), "tip_radius": float(table.outer_radius),
            "casing_radius": float(table.casing_radius),
            "center_distance": float(table.center_distance)}
