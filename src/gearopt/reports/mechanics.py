"""The mechanics views of a simulation report (the loads on the gears and, with moving gears,
their micro-motion; Figures 131, 135b, 136, 137, 152): read from ``forces.parquet`` (and a wear
run's casing profile), nothing recomputed."""

from __future__ import annotations

import numpy as np

BEARINGS = ("driver_bottom", "driver_top", "driven_bottom", "driven_top")


def mechanics_figures(forces, summary, casing=None):
    """Plotly figures of the loads and, with moving gears, of the motion; an all-zero view
    (the axial forces and tilting moments of a spur pump) is replaced by a sentence (a
    ``str``) saying why it is left out.

    Parameters
    ----------
    forces : pandas.DataFrame
        ``forces.parquet`` of the run.
    summary : dict
        ``summary.json`` (its ``mechanics`` block).
    casing : dict, optional
        ``theta_deg`` and ``depth_um`` (label -> array) of a worn casing
        (:func:`casing_views`).
    """
    deg = forces["phi_deg"].to_numpy()
    mech = summary.get("mechanics") or {}
    figs = []
    if _all_zero(forces, ("driver_Fz_", "driven_Fz_")):
        figs.append("Axial forces on the gears (Figure 137): zero over the whole revolution, "
                    "as for every spur pump (no helix: the pressure and the contact push "
                    "radially only), so the panel is left out.")
    else:
        figs.append(_axial_forces(forces, deg, mech))
    if _all_zero(forces, ("driver_Mx_", "driver_My_", "driven_Mx_", "driven_My_")):
        figs.append("Tilting moments from pressure and contact (Figure 152): zero over the "
                    "whole revolution (the loads of a spur pump act in the mid-plane of the "
                    "gears), so the panel is left out.")
    else:
        figs.append(_tilting_moments(forces, deg))
    figs.append(_bearing_loads(forces, deg))
    if "bearing_driver_top_ex_um" not in forces.columns:
        return figs
    figs += [_journal_orbits(forces, mech), _micro_motion(forces, deg, mech),
             _tip_gaps(forces)]
    if casing is not None:
        figs.append(_casing_wear(casing))
    return figs


def _all_zero(forces, prefixes):
    """True when every column starting with one of ``prefixes`` is zero (to round-off)."""
    cols = [c for c in forces.columns if c.startswith(prefixes)]
    if not cols:
        return False
    v = np.abs(forces[cols].to_numpy(dtype=float))
    return bool(np.all(np.nan_to_num(v) <= 1e-9))


def _axial_forces(forces, deg, mech):
    """The axial force components of both gears (Figure 137)."""
    import plotly.graph_objects as go

    fig = go.Figure()
    for gear in ("driver", "driven"):
        for part in ("pressure", "contact"):
            fig.add_trace(go.Scatter(x=deg, y=forces[f"{gear}_Fz_{part}_N"], mode="lines",
                                     name=f"{gear}: {part}"))
        total = forces[f"{gear}_Fz_pressure_N"] + forces[f"{gear}_Fz_contact_N"]
        fig.add_trace(go.Scatter(x=deg, y=total, mode="lines", name=f"{gear}: total",
                                 line={"width": 3}))
    eq262 = mech.get("eq262_axial_force_N")
    if eq262:
        fig.add_trace(go.Scatter(x=[deg[0], deg[-1]], y=[eq262, eq262], mode="lines",
                                 name="Eq 262 (driver, magnitude)", line={"dash": "dot"}))
    fig.update_layout(title="Axial forces on the gears: pressure and contact parts (Figure 137)",
                      xaxis_title="shaft angle of gear 1 [deg]", yaxis_title="force [N]")
    return fig


def _tilting_moments(forces, deg):
    """The tilting moments from pressure and contact of both gears (Figure 152)."""
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    fig = make_subplots(rows=1, cols=2, subplot_titles=("driver", "driven"))
    for c, gear in enumerate(("driver", "driven")):
        for axis in "xy":
            m = forces[f"{gear}_M{axis}_pressure_Nm"] + forces[f"{gear}_M{axis}_contact_Nm"]
            fig.add_trace(go.Scatter(x=deg, y=m, mode="lines", name=f"{gear} M{axis}"),
                          row=1, col=c + 1)
        fig.update_xaxes(title_text="shaft angle of gear 1 [deg]", row=1, col=c + 1)
    fig.update_yaxes(title_text="moment about the gear centre [N m]", row=1, col=1)
    fig.update_layout(title="Tilting moments from pressure and contact (Figure 152)", height=420)
    return fig


def _bearing_loads(forces, deg):
    """The load magnitude of each bearing (with the mesh springs and the casing when the
    gears move)."""
    import plotly.graph_objects as go

    total = "_total" if "bearing_driver_top_Fx_total_N" in forces.columns else ""
    fig = go.Figure()
    merged = []
    for gear in ("driver", "driven"):
        f = {face: np.hypot(forces[f"bearing_{gear}_{face}_Fx{total}_N"],
                            forces[f"bearing_{gear}_{face}_Fy{total}_N"]).to_numpy()
             for face in ("bottom", "top")}
        scale = max(float(np.max(np.abs(f["top"]))), 1.0)
        if np.allclose(f["top"], f["bottom"], rtol=0.0, atol=1e-9 * scale):
            merged.append(gear)
            fig.add_trace(go.Scatter(x=deg, y=f["top"], mode="lines",
                                     name=f"{gear} top = bottom"))
            continue
        for face in ("bottom", "top"):
            fig.add_trace(go.Scatter(x=deg, y=f[face], mode="lines", name=f"{gear} {face}"))
    note = (f" (top and bottom bearings carry the same load: one curve for the {' and '.join(merged)})"
            if merged else "")
    fig.update_layout(title="Bearing loads" + (" (pressure, contact, mesh correction and casing)"
                                               if total else " (pressure and contact)") + note,
                      xaxis_title="shaft angle of gear 1 [deg]", yaxis_title="load [N]")
    return fig


def _journal_orbits(forces, mech):
    """The journal orbits in their clearance circles (Figure 136)."""
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    clearance = mech.get("journal_clearance_um")
    fig = make_subplots(rows=1, cols=2, subplot_titles=("driver", "driven"))
    for c, gear in enumerate(("driver", "driven")):
        for face in ("bottom", "top"):
            name = f"{gear}_{face}"
            fig.add_trace(go.Scatter(x=forces[f"bearing_{name}_ex_um"],
                                     y=forces[f"bearing_{name}_ey_um"], mode="lines",
                                     name=f"{gear} {face} journal"), row=1, col=c + 1)
        if clearance:
            t = np.linspace(0.0, 2.0 * np.pi, 181)
            fig.add_trace(go.Scatter(x=clearance * np.cos(t), y=clearance * np.sin(t),
                                     mode="lines", name="clearance circle",
                                     line={"dash": "dot", "color": "grey"},
                                     showlegend=c == 0), row=1, col=c + 1)
        fig.update_xaxes(title_text="x (towards the other gear) [um]", row=1, col=c + 1,
                         scaleanchor=f"y{c + 1 if c else ''}")
        fig.update_yaxes(title_text="y (towards the outlet) [um]", row=1, col=c + 1)
    fig.update_layout(title="Journal orbits in the bearings (Figure 136; top and bottom differ: "
                            "tilt)", height=480)
    return fig


def _micro_motion(forces, deg, mech):
    """The journal eccentricities and the centre distance against the dual-flank distance
    over the revolution."""
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    fig = make_subplots(rows=2, cols=1, vertical_spacing=0.14,
                        subplot_titles=("journal eccentricities [um]", "centre distance - "
                                        "dual-flank distance [um] (below 0: the mesh springs "
                                        "are compressed)"))
    for name in BEARINGS:
        for axis in "xy":
            fig.add_trace(go.Scatter(x=deg, y=forces[f"bearing_{name}_e{axis}_um"],
                                     mode="lines", name=f"{name.replace('_', ' ')} {axis}"),
                          row=1, col=1)
    dual, ref = mech.get("center_distance_mean_mm"), mech.get("dual_flank_distance_mm")
    for face in ("bottom", "top"):
        cd = forces[f"center_distance_{face}_mm"].to_numpy()
        if ref is not None:
            fig.add_trace(go.Scatter(x=deg, y=(cd - ref) * 1e3, mode="lines",
                                     name=f"centre distance, {face} face"), row=2, col=1)
    fig.update_xaxes(title_text="shaft angle of gear 1 [deg]", row=2, col=1)
    fig.update_layout(title="Micro-motion over the revolution" + (
        f" (mean centre distance {dual:.5f} mm)" if dual else ""), height=700)
    return fig


def _tip_gaps(forces):
    """The radial gap of one tooth tip of each gear around the casing (Figure 135b)."""
    import plotly.graph_objects as go

    fig = go.Figure()
    for gear in ("driver", "driven") if "driver_tip0_gap_um" in forces.columns else ():
        th = forces[f"{gear}_tip0_theta_deg"].to_numpy()
        gap = np.where(forces[f"{gear}_tip0_sealed"].to_numpy() > 0.0,
                       forces[f"{gear}_tip0_gap_um"].to_numpy(), np.nan)
        order = np.argsort(th)
        fig.add_trace(go.Scatter(x=th[order], y=gap[order], mode="lines",
                                 name=f"{gear}: one tooth tip (mean over the face)"))
    fig.update_layout(title="Tip gap of one tooth around the casing (Figure 135b; sealed arc "
                            "only, 270 deg is the inlet side; below 0: into a rigid casing)",
                      xaxis_title="tip angle at the gear centre, from +x [deg]",
                      yaxis_title="gap [um]")
    return fig


def _casing_wear(casing):
    """The wear depth of the bores after a break-in (Figure 131)."""
    import plotly.graph_objects as go

    fig = go.Figure()
    for label, depth in casing["depth_um"].items():
        fig.add_trace(go.Scatter(x=casing["theta_deg"], y=depth, mode="lines", name=label))
    fig.update_layout(title="Casing wear after the break-in (Figure 131): depth of the bore "
                            "at three axial sections",
                      xaxis_title="bore angle from +x [deg]", yaxis_title="wear depth [um]")
    return fig


def casing_views(casing):
    """What the report shows of a worn casing: the bore angles [deg] and the wear depth [um]
    of both gears' bores at the bottom, middle and top sections."""
    n = len(casing.z)
    picks = {"bottom": 0, "middle": n // 2, "top": n - 1}
    return {"theta_deg": np.degrees(casing.theta),
            "depth_um": {f"{gear} {face}": casing.depth[g, :, k] * 1e6
                         for g, gear in enumerate(("driver", "driven"))
                         for face, k in picks.items()}}


MOTION_ROWS = (
    ("eccentricity_ratio_max", "largest journal eccentricity ratio e/C", "{:.4f}"),
    ("min_film_thickness_um", "thinnest journal film [um]", "{:.4g}"),
    ("min_tip_gap_um", "smallest tip gap [um]", "{:.4g}"),
    ("casing_contact_fraction", "fraction of the revolution with a tip on the casing", "{:.3f}"),
    ("casing_penetration_max_um", "deepest tip contact with the rigid casing [um]", "{:.4g}"),
    ("dual_flank_fraction", "dual-flank fraction of the revolution", "{:.3f}"),
    ("mesh_penetration_max_um", "deepest mesh penetration below the dual-flank distance [um]",
     "{:.4g}"),
    ("center_distance_mean_mm", "mean centre distance [mm]", "{:.6f}"),
)


def motion_rows(mech):
    """``(label, text)`` rows of the micro-motion keys of a ``mechanics`` block."""
    rows = []
    for key, label, fmt in MOTION_ROWS:
        if mech.get(key) is not None:
            rows.append((label, fmt.format(mech[key])))
    for name, v in (mech.get("bearing_eccentricity_mean_um") or {}).items():
        rows.append((f"mean eccentricity {name.replace('_', ' ')} (x, y) [um]",
                     f"{v[0]:.4g}, {v[1]:.4g}"))
    for name, v in (mech.get("bearing_load_total_max_N") or {}).items():
        rows.append((f"peak total bearing load {name.replace('_', ' ')} (with the mesh "
                     "springs and the casing) [N]", f"{v:.5g}"))
    for name, v in (mech.get("tip_gap_mean_um") or {}).items():
        rows.append((f"mean sealed tip gap {name.replace('_', ', ')} side [um]", f"{v:.4g}"))
    return rows
