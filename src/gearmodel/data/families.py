"""Design files of the non-involute families: cosine rack (Section 2.2.2) and CCHGP (2.2.1).

``gearopt evaluate`` reads the ``family`` key first; these families get their own schema and
metrics (the involute families are in :mod:`gearopt.inputs`).
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from gearmodel.data.validation import json_ready
from gearmodel.errors import InputError
from gearmodel.profiles import cchgp, cosine


class CosineDesign(BaseModel):
    """A cosine-rack gear pair (Eq 42): ``beta = A/m``; module and width optional [mm]."""

    model_config = ConfigDict(extra="forbid")
    name: str = ""
    source: str = ""
    family: Literal["cosine"]
    teeth: int = Field(ge=3, le=1000)
    beta: float = Field(gt=0.0, le=20.0)
    module_mm: float | None = Field(default=None, gt=0.0, le=1000.0)
    width_mm: float | None = Field(default=None, gt=0.0, le=1e4)

    def metrics(self):
        z, b = self.teeth, self.beta
        lo, hi = cosine.beta_lower_bound(), float(cosine.beta_upper_bound(z))
        reasons = []
        if b < lo:
            reasons.append(f"beta {b:g} below the contact-ratio bound {lo:.6g} (Eq 57)")
        if b > hi:
            reasons.append(f"beta {b:g} above the singularity bound {hi:.6g} (Eq 49): the tooth "
                           "tip has a cusp")
        q, ptp, of1 = (float(v) for v in cosine.flow_summary(z, b))
        out = {
            "family": "cosine", "teeth": z, "beta": b, "beta_min": lo, "beta_max": hi,
            "of1": of1, "mean_flow": q, "peak_to_peak": ptp,
            "tip_radius": float(cosine.tip_radius(z, b)),
            "root_radius": float(cosine.root_radius(z, b)),
            "equivalent_pressure_angle_deg": math.degrees(float(cosine.equivalent_pressure_angle(b))),
            "displacement_cc_rev": None,
        }
        if self.module_mm is not None and self.width_mm is not None:
            out["displacement_cc_rev"] = 2 * math.pi * q * self.module_mm ** 2 * self.width_mm / 1e3
        out.update(feasible=not reasons, reasons=reasons, name=self.name)
        return json_ready(out)


class CchgpDesign(BaseModel):
    """An involute/circular-arc continuous-contact helical pair (Eqs 35-41), mm and degrees."""

    model_config = ConfigDict(extra="forbid")
    name: str = ""
    source: str = ""
    family: Literal["cchgp"]
    teeth: int = Field(ge=3, le=1000)
    transverse_module_mm: float = Field(gt=0.0, le=1000.0)
    transverse_pressure_angle_deg: float = Field(gt=0.0, lt=90.0)
    width_mm: float = Field(gt=0.0, le=1e4)
    helix_angle_deg: float = Field(ge=0.0, lt=80.0)
    addendum_radius_mm: float | None = Field(default=None, gt=0.0)
    casing_radius_mm: float | None = Field(default=None, gt=0.0)
    # the casing opens symmetrically about the line of centres (the chamber model's one
    # opening angle, as the simulation file's geometry.opening_angle_deg): end = 360 - start
    casing_opening_start_deg: float | None = Field(default=None, gt=0.0, lt=90.0)
    casing_opening_end_deg: float | None = None
    journal_bearing_center_distance_mm: float | None = Field(default=None, gt=0.0)
    journal_bearing_radial_clearance_mm: float | None = Field(default=None, ge=0.0)
    axial_gap_each_side_mm: float | None = Field(default=None, ge=0.0)

    @model_validator(mode="after")
    def _opening(self):
        start, end = self.casing_opening_start_deg, self.casing_opening_end_deg
        if end is not None:
            want = 360.0 - (start if start is not None else 60.0)
            if not math.isclose(end, want, abs_tol=1e-6):
                raise ValueError(
                    f"casing_opening_end_deg = {end:g}: the chamber model opens the casing "
                    "symmetrically about the line of centres (allowed: 360 - "
                    f"casing_opening_start_deg = {want:g}, or omit it)")
        return self

    def check(self, where):
        """Raise :class:`gearmodel.errors.InputError` with the first of :meth:`problems`
        (before any chamber or outline is built)."""
        found = self.problems()
        if found:
            more = f" (+{len(found) - 1} more)" if len(found) > 1 else ""
            raise InputError(f"{where}: cannot be built: {found[0]}{more}")
        return self

    def problems(self):
        """Why this pair's derived numbers would not be physical: a list of one-line reasons
        naming the field and the allowed range (empty: none). The profile needs the involute
        to reach the root arc (``tan(alpha) >= pi/(2N)``, Eq 36); a truncated tip
        ``addendum_radius_mm`` lies between the involute's tip end B (below it the contact
        line is cut) and the untruncated tip ``R + r`` (Eq 35), below the casing."""
        N, m = self.teeth, self.transverse_module_mm
        a = math.radians(self.transverse_pressure_angle_deg)
        R = m * N / 2.0
        out = []
        theta_b, theta_c = cchgp.involute_roll_limits(N, a)
        if theta_c < 0.0:
            lo = math.degrees(math.atan(math.pi / (2.0 * N)))
            out.append(f"transverse_pressure_angle_deg = {self.transverse_pressure_angle_deg:g}:"
                       f" the involute does not reach the root arc with {N} teeth (Eq 36; "
                       f"allowed: >= {lo:.4f})")
        tip = float(cchgp.tip_radius(R, N, a))
        r_b = float(cchgp.base_radius(R, a)) * math.hypot(1.0, float(theta_b))
        ra = self.addendum_radius_mm
        if ra is not None and not r_b <= ra <= tip * (1.0 + 1e-9):
            out.append(f"addendum_radius_mm = {ra:g}: allowed {r_b:.4f} (the involute's tip end, "
                       f"below it the contact is cut) .. {tip:.4f} (the tip R + r of Eq 35 for "
                       f"{N} teeth at {self.transverse_pressure_angle_deg:g} deg)")
        rc = self.casing_radius_mm
        if rc is not None and not rc > (ra if ra is not None else tip):
            out.append(f"casing_radius_mm = {rc:g}: allowed above the tip radius "
                       f"{ra if ra is not None else tip:.4f} mm")
        return out

    def metrics(self):
        N, m, H = self.teeth, self.transverse_module_mm, self.width_mm
        a = math.radians(self.transverse_pressure_angle_deg)
        beta = math.radians(self.helix_angle_deg)
        R = m * N / 2.0
        cr = float(cchgp.helix_contact_ratio(H, beta, m))
        reasons = self.problems()
        if cr < 1.0 - 1e-3:
            reasons.append(f"helix contact ratio {cr:.4f} < 1: the contact is not continuous "
                           "(Eq 41)")
        ra = None if reasons else self.addendum_radius_mm
        out = {
            "family": "cchgp", "teeth": N, "pitch_radius_mm": R,
            "tip_radius_mm": float(cchgp.tip_radius(R, N, a)),
            "root_radius_mm": float(cchgp.root_radius(R, N, a)),
            "profile_contact_ratio": float(cchgp.profile_contact_ratio(N, a)),
            "helix_contact_ratio": cr,
            "helix_rotation_deg": math.degrees(float(cchgp.helix_rotation(H, beta, N, m))),
            "helix_angle_for_continuous_contact_deg":
                math.degrees(float(cchgp.helix_angle_for_contact_ratio(1.0, H, m))),
            # peak-to-peak of Eq 175 over the mean flow (a fraction, like OF1)
            "non_uniformity": float(cchgp.flow_fluctuation(cr, N, m, a, H)
                                    / cchgp.mean_flow(N, m, a, H)),
            "displacement_cc_rev": float(cchgp.displacement(N, m, a, H)) / 1e3,
            # no truncated value of a tip that is not on the profile (see problems())
            "displacement_truncated_cc_rev": (None if ra is None else
                                              float(cchgp.displacement(N, m, a, H, ra)) / 1e3),
        }
        out.update(feasible=not reasons, reasons=reasons, name=self.name)
        return json_ready(out)


FAMILY_MODELS = {"cosine": CosineDesign, "cchgp": CchgpDesign}
