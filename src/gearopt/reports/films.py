"""The lateral-film views of a simulation report (Figures 153-155, 157): read from
``films.npz`` (the arrays of :func:`gearopt.services.simulate.films_arrays`), nothing
recomputed. The nodal fields are drawn on a regular grid by linear interpolation inside the
face mesh's own triangles (display only)."""

from __future__ import annotations

import numpy as np

FACE_LABELS = ("driver top", "driver bottom", "driven top", "driven bottom")


def load_films(path):
    """The arrays of a ``films.npz``."""
    with np.load(path, allow_pickle=False) as z:
        return {k: z[k] for k in z.files}


def _locate(G, points, triangles):
    """Triangle of the mesh ``(points, triangles)`` holding every grid point ``G`` (-1
    outside) and its barycentric weights."""
    P = points[triangles]                                   # (M, 3, 2)
    a, b, c = P[:, 0], P[:, 1], P[:, 2]
    det = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (c[:, 0] - a[:, 0]) * (b[:, 1] - a[:, 1])
    tri = np.full(len(G), -1)
    lam = np.zeros((len(G), 3))
    lo, hi = points.min(axis=0), points.max(axis=0)
    cand = np.flatnonzero(np.all((G >= lo) & (G <= hi), axis=1))
    for k in range(0, len(cand), 1000):                     # blocks of grid points
        idx = cand[k:k + 1000]
        g = G[idx, None, :]
        l1 = ((g[..., 0] - a[:, 0]) * (c[:, 1] - a[:, 1])
              - (c[:, 0] - a[:, 0]) * (g[..., 1] - a[:, 1])) / det
        l2 = ((b[:, 0] - a[:, 0]) * (g[..., 1] - a[:, 1])
              - (g[..., 0] - a[:, 0]) * (b[:, 1] - a[:, 1])) / det
        l0 = 1.0 - l1 - l2
        inside = (l0 >= -1e-12) & (l1 >= -1e-12) & (l2 >= -1e-12)
        rows = np.flatnonzero(inside.any(axis=1))
        first = np.argmax(inside[rows], axis=1)
        tri[idx[rows]] = first
        lam[idx[rows]] = np.column_stack([l0[rows, first], l1[rows, first], l2[rows, first]])
    return tri, lam


def _interp(field, triangles, tri, lam):
    v = np.full(len(tri), np.nan)
    ok = tri >= 0
    v[ok] = np.sum(field[triangles[tri[ok]]] * lam[ok], axis=1)
    return v


def _rotated(points, angle, shift):
    c, s = np.cos(angle), np.sin(angle)
    return points @ np.array([[c, -s], [s, c]]).T + shift


def _pump_frame_maps(films, key, scale, k=0, nx=170):
    """Per face level (top, bottom): grid axes and the field of both gears drawn at their
    places in the pump frame (driver at the origin, driven at ``(a, 0)``) [mm]."""
    pts, tris = films["points"] * 1e3, films["triangles"]
    a = float(films["center_distance"]) * 1e3
    r = float(np.max(np.hypot(pts[:, 0], pts[:, 1])))
    xs = np.linspace(-r, a + r, nx)
    ys = np.linspace(-r, r, int(nx * 2 * r / (a + 2 * r)))
    X, Y = np.meshgrid(xs, ys)
    G = np.column_stack([X.ravel(), Y.ravel()])
    out = []
    for level in (0, 1):                                    # FACES: top = 0, 2; bottom = 1, 3
        z = np.full(len(G), np.nan)
        for gear, f in ((0, level), (1, 2 + level)):
            shift = np.array([a * gear, 0.0])
            tri, lam = _locate(G, _rotated(pts, films["frame_angles"][k][f], shift), tris)
            v = _interp(films[key][k][f] * scale, tris, tri, lam)
            z = np.where(np.isnan(z), v, z)
        out.append(z.reshape(len(ys), len(xs)))
    return xs, ys, out


def film_figures(films, summary):
    """Plotly figures of the films.

    Parameters
    ----------
    films : dict
        ``films.npz`` of the run (:func:`load_films`).
    summary : dict
        ``summary.json`` (its ``lateral`` block).
    """
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    figs = []
    omega_t = None
    t_field = films["field_t"]
    st = films["sample_t"]
    if len(st) > 1:
        T = (st[-1] - st[0]) * len(st) / (len(st) - 1)

        def omega_t(t):
            return np.degrees(2.0 * np.pi * (np.asarray(t) - st[0]) / T)
    phase = f" at {omega_t(t_field[0]):.0f} deg" if omega_t is not None and len(t_field) else ""
    for key, scale, unit, title, fig_no in (
            ("fields", 1e-5, "bar", "Film pressure", "Figure 154"),
            ("gaps", 1e6, "um", "Gap height", "Figure 153")):
        xs, ys, maps = _pump_frame_maps(films, key, scale)
        lo = float(min(np.nanmin(m) for m in maps))
        hi = float(max(np.nanmax(m) for m in maps))
        if key == "gaps" and hi - lo < 1.0:
            # a uniform gap: a +-0.5 um scale instead of the colours of round-off
            mid = 0.5 * (lo + hi)
            lo, hi = mid - 0.5, mid + 0.5
        fig = make_subplots(rows=2, cols=1, vertical_spacing=0.1, subplot_titles=(
            "top faces (driver left, driven right)", "bottom faces"))
        for level in (0, 1):
            fig.add_trace(go.Heatmap(x=xs, y=ys, z=maps[level], coloraxis="coloraxis"),
                          row=level + 1, col=1)
            fig.update_xaxes(title_text="x in the pump frame [mm]", range=[xs[0], xs[-1]],
                             constrain="domain", row=level + 1, col=1)
            fig.update_yaxes(title_text="y [mm] (outlet +)", scaleanchor=f"x{level + 1 if level else ''}",
                             row=level + 1, col=1)
        fig.update_layout(title=f"{title} of the four lateral films{phase} [{unit}] ({fig_no})",
                          coloraxis={"colorscale": "Viridis", "cmin": lo, "cmax": hi,
                                     "colorbar": {"title": {"text": unit}}},
                          height=780)
        figs.append(fig)
    # axial force components (Figure 155)
    deg = omega_t(st) if omega_t is not None else np.arange(len(st))
    fig = make_subplots(rows=1, cols=2, subplot_titles=("driver", "driven"))
    for g, gear in enumerate(("driver", "driven")):
        parts = (("radial surfaces + contact", films["sample_external"][:, g]),
                 ("lateral films", films["sample_film"][:, g]),
                 ("balancing piston", films["sample_piston"][:, g]))
        total = sum(v for _, v in parts)
        for lab, v in parts + (("total", total),):
            fig.add_trace(go.Scatter(x=deg, y=v, mode="lines", name=f"{gear}: {lab}",
                                     line={"width": 3 if lab == "total" else 1.5}),
                          row=1, col=g + 1)
        fig.update_xaxes(title_text="shaft angle of gear 1 [deg]", row=1, col=g + 1)
    fig.update_yaxes(title_text="axial force on the gear, up + [N]", row=1, col=1)
    fig.update_layout(title="Axial force components (Figure 155)", height=460)
    figs.append(fig)
    # axial motion and the thinnest film of every face (Figure 157)
    lat = summary.get("lateral") or {}
    fig = make_subplots(rows=1, cols=2, subplot_titles=(
        "axial position of the gears [um] (up +)", "thinnest film of each face [um]"))
    for g, gear in enumerate(("driver", "driven")):
        fig.add_trace(go.Scatter(x=deg, y=films["sample_z"][:, g] * 1e6, mode="lines",
                                 name=f"{gear} axial position"), row=1, col=1)
    fdeg = omega_t(films["t"]) if omega_t is not None else np.arange(len(films["t"]))
    for f in range(4):
        fig.add_trace(go.Scatter(x=fdeg, y=films["h_min"][:, f] * 1e6, mode="lines",
                                 name=f"{FACE_LABELS[f]} film"), row=1, col=2)
    limit = lat.get("min_film_limit_um")
    if limit:
        fig.add_trace(go.Scatter(x=[fdeg[0], fdeg[-1]], y=[limit, limit], mode="lines",
                                 name="min_film", line={"dash": "dot"}), row=1, col=2)
    for c in (1, 2):
        fig.update_xaxes(title_text="shaft angle of gear 1 [deg]", row=1, col=c)
    fig.update_layout(title=f"Axial motion ({lat.get('axial', 'static')}) and film thickness "
                            "(Figure 157)", height=460)
    figs.append(fig)
    return figs


#: (key, label) of the lateral block in the summary table
LATERAL_ROWS = (
    ("axial_external_driver_N", "axial load of the radial surfaces and contact, driver [N]"),
    ("axial_external_driven_N", "axial load of the radial surfaces and contact, driven [N]"),
    ("axial_film_force_driver_N", "axial force of the films, driver [N]"),
    ("axial_film_force_driven_N", "axial force of the films, driven [N]"),
    ("axial_piston_driver_N", "balancing piston, driver [N]"),
    ("axial_piston_driven_N", "balancing piston, driven [N]"),
    ("balance_thrust_driver_N", "thrust the axial balance must supply, driver [N]"),
    ("balance_thrust_driven_N", "thrust the axial balance must supply, driven [N]"),
    ("balance_piston_mm_driver", "delivery-pressure piston that supplies it, driver [mm]"),
    ("balance_piston_mm_driven", "delivery-pressure piston that supplies it, driven [mm]"),
    ("film_torque_loss_Nm", "torque loss of the four films [N m]"),
    ("film_leakage_lpm", "film throughflow [L/min]"),
    ("film_drain_lpm", "film flow into the shaft drains [L/min]"),
)


def film_rows(lat):
    """``(label, text)`` rows of the summary's ``lateral`` block."""
    rows = [("lateral films", f"Reynolds, axial {lat.get('axial')}, {lat.get('film_steps')} "
                              f"film steps per revolution, {lat.get('gap_um'):g} um mean gap")]
    for key, label in LATERAL_ROWS:
        v = lat.get(key)
        if v is not None:
            rows.append((label, f"{v:.5g}"))
    films = lat.get("min_film_um") or {}
    if films:
        rows.append(("thinnest film (driver top, driver bottom, driven top, driven bottom) [um]",
                     ", ".join(f"{films[k]:.4g}" for k in films)))
    if "film_ok" in lat:
        rows.append(("every film above min_film "
                     f"({lat.get('min_film_limit_um', 0):g} um)", "yes" if lat["film_ok"] else "NO"))
    return rows
