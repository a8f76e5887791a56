"""Figures of the campaign report about the fronts: Pareto fronts, Sobol cloud, selected designs,
convergence, parallel coordinates, active constraints and the MCDM weight sweep."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from gearmodel.design.constraints import DESCRIPTIONS, EXPLICIT, IMPLICIT
from gearopt.reports.html import TEMPLATE, color, is_finite, is_missing
from gearopt.search.mcdm import METHODS, select

__all__ = ["mcdm_sweep", "active_fractions", "teeth_front"]
# --------------------------------------------------------------------------------------
# figures


_DASHES = ("solid", "dash", "dot", "dashdot", "longdash", "longdashdot")
_SYMBOLS = ("circle", "square", "triangle-up", "diamond", "cross", "x", "pentagon", "hexagon")


def tip_widths(*frames):
    """Distinct finite ``tip_width_min`` values over ``frames`` (a TW sweep when more than one)."""
    vals = set()
    for df in frames:
        if "tip_width_min" in df.columns:
            v = pd.to_numeric(df["tip_width_min"], errors="coerce").to_numpy(dtype=float)
            vals.update(float(x) for x in v[np.isfinite(v)])
    return sorted(vals)


def _groups(df, teeth, tws):
    """``(label, rows, colour index, TW index)`` per tooth count, or per (TW, tooth count) when
    ``tws`` holds more than one value (a tip-width sweep); empty groups are skipped."""
    if df.empty or "teeth" not in df.columns:
        return []
    out = []
    if len(tws) > 1 and "tip_width_min" in df.columns:
        tw_col = pd.to_numeric(df["tip_width_min"], errors="coerce").to_numpy(dtype=float)
        for j, tw in enumerate(tws):
            on_tw = np.isclose(tw_col, tw, rtol=0.0, atol=1e-12)
            for i, z in enumerate(teeth):
                sub = df[on_tw & (df["teeth"] == z).to_numpy()]
                if not sub.empty:
                    out.append((f"TW = {tw:g}, z = {z}", sub, i, j))
        return out
    for i, z in enumerate(teeth):
        sub = df[df["teeth"] == z]
        if not sub.empty:
            out.append((f"z = {z}", sub, i, 0))
    return out


#: hover labels of the design variables (lengths in module units)
_HOVER_VARS = (("x", "x", "{:.4f}"), ("ha", "h_a", "{:.4f}"), ("hb", "h_b", "{:.4f}"),
               ("alpha_d_deg", "α_d", "{:.3f}°"), ("alpha_c_deg", "α_c", "{:.3f}°"),
               ("rho_d", "ρ_d", "{:.4f}"), ("rho_c", "ρ_c", "{:.4f}"), ("beta", "β", "{:.6f}"),
               ("tip_width_min", "TW", "{:g}"))


def _hover(df, source):
    """Per row of ``df``: its design variables (module units, degrees) and its row in
    ``source`` (``pareto.csv`` or ``selected.csv``), for the hover boxes."""
    out = []
    for i, r in df.iterrows():
        parts = [f"{lab} = {fmt.format(float(r[c]))}" for c, lab, fmt in _HOVER_VARS
                 if c in df.columns and is_finite(r[c])]
        lines = [", ".join(parts[k:k + 4]) for k in range(0, len(parts), 4)]
        out.append("<br>".join(lines + [f"{source} row {i}"]))
    return out


def teeth_front(pareto):
    """The per-tooth-count front rows of ``pareto.csv`` (``front == "teeth"``)."""
    return _teeth_front(pareto)


def _teeth_front(pareto):
    if not {"front", "teeth", "of1", "of2"}.issubset(pareto.columns):
        return pareto.iloc[0:0]
    return pareto[pareto["front"].astype(str) == "teeth"]


def fig_pareto(pareto, selected, teeth):
    import plotly.graph_objects as go

    fig = go.Figure()
    have = {"teeth", "of1", "of2"}.issubset(pareto.columns)
    front = pareto[pareto["front"].astype(str) == "teeth"] if have and "front" in pareto else pareto.iloc[0:0]
    tws = tip_widths(pareto, selected)
    sweep = len(tws) > 1
    for label, f, i, j in _groups(front, teeth, tws):
        f = f.sort_values("of1")
        fig.add_trace(go.Scatter(x=100.0 * f["of1"], y=f["of2"], mode="lines+markers",
                                 name=label, line=dict(color=color(i), width=3,
                                                       dash=_DASHES[j % len(_DASHES)]),
                                 marker=dict(size=8, color=color(i),
                                             symbol=_SYMBOLS[j % len(_SYMBOLS)]),
                                 text=_hover(f, "pareto.csv"),
                                 hovertemplate=f"{label}<br>OF1 %{{x:.4f}} %, OF2 %{{y:.4f}}"
                                               "<br>%{text}<extra></extra>"))
    glob = pareto[pareto["front"].astype(str) == "global"].sort_values("of1") if have and "front" in pareto else pareto.iloc[0:0]
    glob_sets = ([(f"global front, TW = {tw:g}", g) for tw, g in
                  ((tw, glob[np.isclose(glob["tip_width_min"].to_numpy(dtype=float), tw, rtol=0.0, atol=1e-12)])
                   for tw in tws) if not g.empty]
                 if sweep and "tip_width_min" in glob.columns else [("global front", glob)])
    for j, (gname, g) in enumerate(glob_sets):
        if g.empty:
            continue
        fig.add_trace(go.Scatter(
            x=100.0 * g["of1"], y=g["of2"], mode="lines+markers", name=gname,
            line=dict(color="black", width=1, dash="dot"),
            marker=dict(size=3, color="black", symbol=("circle", "square", "diamond",
                                                       "triangle-up")[j % 4]),
            text=[f"z = {int(r['teeth'])}<br>{h}" for (_, r), h in zip(g.iterrows(), _hover(g, "pareto.csv"))]
            if "teeth" in g else None,
            hovertemplate=f"{gname}, %{{text}}<br>OF1 %{{x:.4f}} %, OF2 %{{y:.4f}}<extra></extra>"))
    if not selected.empty and {"of1", "of2"}.issubset(selected.columns):
        text = [f"z = {int(z)}" for z in selected["teeth"]]
        if sweep and "tip_width_min" in selected.columns:
            text = [f"TW = {tw:g}, {t}" if is_finite(tw) else t
                    for tw, t in zip(selected["tip_width_min"], text)]
        text = [f"{t}<br>{h}" for t, h in zip(text, _hover(selected, "selected.csv"))]
        fig.add_trace(go.Scatter(
            x=100.0 * selected["of1"], y=selected["of2"], mode="markers", name="selected (MCDM)",
            marker=dict(size=15, symbol="star-open", color="#b8860b", line=dict(width=2)),
            text=text,
            hovertemplate="selected, %{text}<br>OF1 %{x:.4f} %, OF2 %{y:.4f}<extra></extra>"))
    if not fig.data:
        return None
    zoom = _zoom_buttons(_groups(front, teeth, tws))
    if zoom:
        fig.update_layout(updatemenus=[dict(type="dropdown", buttons=zoom, x=1.0, xanchor="right",
                                            y=1.12, yanchor="top", showactive=True, active=0)])
    fig.update_layout(template=TEMPLATE, height=560,
                      title="Pareto fronts per tooth count and global front"
                            + (" (tip-width sweep: line style = TW)" if sweep else ""),
                      xaxis_title="OF1: flow non-uniformity δ/Q_mean [%]",
                      yaxis_title="OF2: pump volume / displacement V̂_pump/Q̂_mean [-]",
                      legend=dict(orientation="v"))
    return fig


def _zoom_buttons(groups):
    """Dropdown buttons that zoom the objective plane on one front (the fronts of different
    tooth counts lie far apart, each is a short curve at the scale of all)."""
    if len(groups) < 2:
        return []
    buttons = [dict(label="all fronts", method="relayout",
                    args=[{"xaxis.autorange": True, "yaxis.autorange": True}])]
    for label, f, _, _ in groups:
        x, y = 100.0 * f["of1"].to_numpy(dtype=float), f["of2"].to_numpy(dtype=float)
        x, y = x[np.isfinite(x)], y[np.isfinite(y)]
        if not x.size or not y.size:
            continue
        px = max(0.08 * (x.max() - x.min()), 1e-6 * max(abs(x.max()), 1e-12))
        py = max(0.08 * (y.max() - y.min()), 1e-6 * max(abs(y.max()), 1e-12))
        buttons.append(dict(label=f"zoom on {label}", method="relayout",
                            args=[{"xaxis.range": [x.min() - px, x.max() + px],
                                   "yaxis.range": [y.min() - py, y.max() + py]}]))
    return buttons


def fig_cloud(ev, pareto, teeth, max_points=20000):
    import plotly.graph_objects as go

    fig = go.Figure()
    need = {"teeth", "of1", "of2", "feasible"}
    if not need.issubset(ev.columns):
        return None, []
    stage = ev["stage"].astype(str) if "stage" in ev.columns else pd.Series("sobol", index=ev.index)
    cloud = ev[(stage == "sobol") & ev["feasible"]]
    have_front = {"teeth", "of1", "of2", "front"}.issubset(pareto.columns)
    shown = []
    for i, z in enumerate(teeth):
        c = cloud[cloud["teeth"] == z]
        f = (pareto[(pareto["front"].astype(str) == "teeth") & (pareto["teeth"] == z)].sort_values("of1")
             if have_front else pareto.iloc[0:0])
        if c.empty and f.empty:
            continue
        if len(c) > max_points:
            c = c.sample(max_points, random_state=0)
        vis = len(shown) == 0
        fig.add_trace(go.Scatter(x=100.0 * c["of1"], y=c["of2"], mode="markers",
                                 name=f"z = {z}: feasible Sobol designs ({len(c)})", visible=vis,
                                 marker=dict(size=6, color=color(i), opacity=0.45),
                                 hovertemplate="OF1 %{x:.4f} %<br>OF2 %{y:.4f}<extra>Sobol</extra>"))
        fx = 100.0 * f["of1"] if "of1" in f.columns else []
        fy = f["of2"] if "of2" in f.columns else []
        fig.add_trace(go.Scatter(x=fx, y=fy, mode="lines+markers",
                                 name=f"z = {z}: Pareto front", visible=vis,
                                 line=dict(color="black", width=2), marker=dict(size=6, color="black"),
                                 hovertemplate="OF1 %{x:.4f} %<br>OF2 %{y:.4f}<extra>front</extra>"))
        shown.append(z)
    if not shown:
        return None, []
    n = 2 * len(shown)
    buttons = []
    for k, z in enumerate(shown):
        vis = [False] * n
        vis[2 * k] = vis[2 * k + 1] = True
        buttons.append(dict(label=f"z = {z}", method="update",
                            args=[{"visible": vis}, {"title.text": f"Feasible Sobol designs and Pareto front, z = {z}"}]))
    buttons.append(dict(label="all", method="update",
                        args=[{"visible": [True] * n}, {"title.text": "Feasible Sobol designs and Pareto fronts, all tooth counts"}]))
    fig.update_layout(
        template=TEMPLATE, height=560,
        title=f"Feasible Sobol designs and Pareto front, z = {shown[0]}",
        xaxis_title="OF1: flow non-uniformity [%]", yaxis_title="OF2: V̂_pump/Q̂_mean [-]",
        updatemenus=[dict(type="dropdown", buttons=buttons, x=1.0, xanchor="right", y=1.12,
                          yanchor="top", showactive=True, active=0)])
    return fig, shown


def _fmt(v, digits):
    try:
        f = float(v)
    except (TypeError, ValueError):
        return "" if v is None else str(v)
    if not math.isfinite(f):
        return "–"
    return f"{f:.{digits}f}"


def fig_selected(selected):
    import plotly.graph_objects as go

    spec = [  # column, header, formatter
        ("teeth", "z", lambda v: _fmt(v, 0)),
        ("x", "x [module]", lambda v: _fmt(v, 4)),
        ("ha", "h_a [module]", lambda v: _fmt(v, 4)),
        ("hb", "h_b [module]", lambda v: _fmt(v, 4)),
        ("alpha_d_deg", "α_d [deg]", lambda v: _fmt(v, 3)),
        ("alpha_c_deg", "α_c [deg]", lambda v: _fmt(v, 3)),
        ("rho_d", "ρ_d [module]", lambda v: _fmt(v, 4)),
        ("rho_c", "ρ_c [module]", lambda v: _fmt(v, 4)),
        ("beta", "β = A/m [-]", lambda v: _fmt(v, 6)),
        ("beta_min", "β min (Eq 57)", lambda v: _fmt(v, 6)),
        ("beta_max", "β max (Eq 49)", lambda v: _fmt(v, 6)),
        ("tip_radius", "tip radius [module]", lambda v: _fmt(v, 4)),
        ("of1", "OF1 [%]", lambda v: _fmt(100.0 * float(v), 4) if is_finite(v) else "–"),
        ("of2", "OF2 [-]", lambda v: _fmt(v, 4)),
        ("contact_ratio", "CR [-]", lambda v: _fmt(v, 4)),
        ("tip_width", "tip width [module]", lambda v: _fmt(v, 4)),
        ("backlash_check", "BC [-]", lambda v: _fmt(v, 4)),
        ("active_constraints", "active constraints", lambda v: "" if is_missing(v) else str(v).replace(";", "; ")),
        ("mcdm_method", "MCDM", lambda v: "" if is_missing(v) else str(v)),
        ("extreme", "extreme", lambda v: "" if is_missing(v) else ("yes" if bool(v) else "no")),
    ]
    cols = [s for s in spec if s[0] in selected.columns
            and not selected[s[0]].map(is_missing).all()]
    if not cols or selected.empty:
        return None
    values = [[fmt(v) for v in selected[c]] for c, _, fmt in cols]
    fig = go.Figure(go.Table(
        columnwidth=[28 if c in ("teeth",) else 110 if c == "active_constraints" else 52 for c, _, _ in cols],
        header=dict(values=[h for _, h, _ in cols], fill_color="#dde6f0", align="center",
                    font=dict(size=12)),
        cells=dict(values=values, align="center", font=dict(size=12), height=24)))
    fig.update_layout(template=TEMPLATE, height=120 + 26 * len(selected),
                      margin=dict(l=10, r=10, t=40, b=10),
                      title="Selected designs (lengths in module units [module], angles in degrees)")
    return fig


def fig_convergence(conv, teeth, tws, notes):
    import plotly.graph_objects as go

    if conv.empty:
        return None
    if not np.isfinite(conv["hv"].to_numpy(dtype=float)).any():
        notes.append("convergence.csv has no finite hypervolume (column hv).")
        return None
    conv = conv[np.isfinite(conv["generation"].to_numpy(dtype=float))
                & np.isfinite(conv["hv"].to_numpy(dtype=float))]
    island = (conv["island"].to_numpy(dtype=float) if "island" in conv.columns
              else np.full(len(conv), -1.0))
    conv = conv.assign(_island=np.where(np.isfinite(island), island, -1.0))
    fig = go.Figure()
    for label, g, i, j in _groups(conv, teeth, tws):
        pooled = g[g["_island"] < 0].sort_values("generation")
        isl = g[g["_island"] >= 0]
        has_pooled = not pooled.empty
        if has_pooled:
            if pooled["generation"].duplicated().any():      # resumed runs may repeat rows
                pooled = pooled.drop_duplicates("generation", keep="last")
            fig.add_trace(go.Scatter(
                x=pooled["generation"], y=pooled["hv"], mode="lines", name=label,
                legendgroup=label, line=dict(color=color(i), width=2.5, dash=_DASHES[j % len(_DASHES)]),
                customdata=pooled["front_size"] if "front_size" in pooled.columns else None,
                hovertemplate=(f"{label}, all islands<br>generation %{{x}}<br>HV %{{y:.5f}}"
                               + ("<br>front size %{customdata}" if "front_size" in pooled.columns else "")
                               + "<extra></extra>")))
        ids = sorted(int(k) for k in isl["_island"].unique())
        for n, k in enumerate(ids):
            c = isl[isl["_island"] == k].sort_values("generation").drop_duplicates("generation", keep="last")
            fig.add_trace(go.Scatter(
                x=c["generation"], y=c["hv"], mode="lines",
                name=f"{label}: islands ({len(ids)})", legendgroup=f"{label} islands",
                showlegend=n == 0, visible="legendonly" if has_pooled else True,
                opacity=0.45, line=dict(color=color(i), width=1, dash=_DASHES[j % len(_DASHES)]),
                hovertemplate=f"{label}, island {k}<br>generation %{{x}}<br>HV %{{y:.5f}}<extra></extra>"))
    if not fig.data:
        return None
    fig.update_layout(template=TEMPLATE, height=500,
                      title="Hypervolume per generation (thick: all islands pooled; "
                            "click the 'islands' legend entries to show single islands)",
                      xaxis_title="generation",
                      yaxis_title="normalised hypervolume [-] (objectives / reference point)",
                      legend=dict(groupclick="togglegroup"))
    return fig


def fig_parcoords(pareto, teeth, tws):
    import plotly.graph_objects as go

    front = _teeth_front(pareto)
    if front.empty:
        return None
    front = front.assign(of1_pct=100.0 * front["of1"])
    spec = [("teeth", "z"), ("x", "x [module]"), ("ha", "h_a [module]"), ("hb", "h_b [module]"),
            ("alpha_d_deg", "α_d [deg]"), ("alpha_c_deg", "α_c [deg]"), ("rho_d", "ρ_d [module]"),
            ("rho_c", "ρ_c [module]"), ("of1_pct", "OF1 [%]"), ("of2", "OF2 [-]")]
    if len(tws) > 1 and "tip_width_min" in front.columns:
        spec.insert(1, ("tip_width_min", "TW [module]"))
    spec = [(c, h) for c, h in spec if c in front.columns
            and np.isfinite(front[c].to_numpy(dtype=float)).any()]
    if len(spec) < 2 or spec[0][0] != "teeth":
        return None
    cols = [c for c, _ in spec]
    data = front[np.all(np.isfinite(front[cols].to_numpy(dtype=float)), axis=1)]
    if data.empty:
        return None
    zs = [z for z in teeth if (data["teeth"] == z).any()]
    k = data["teeth"].map({z: n for n, z in enumerate(zs)}).to_numpy(dtype=float)
    m = max(len(zs), 1)
    scale = []
    for n, z in enumerate(zs):   # stepwise colour scale: one palette colour per tooth count
        scale += [[n / m, color(teeth.index(z))], [(n + 1) / m, color(teeth.index(z))]]
    if len(zs) == 1:
        scale = [[0.0, scale[0][1]], [1.0, scale[0][1]]]
    dims = []
    for c, h in spec:
        v = data[c].to_numpy(dtype=float)
        d = dict(label=h, values=v)
        if c == "teeth":
            d.update(tickvals=zs, ticktext=[str(z) for z in zs])
            if len(zs) == 1:
                d["range"] = [zs[0] - 1, zs[0] + 1]
        dims.append(d)
    fig = go.Figure(go.Parcoords(
        line=dict(color=k + 0.5, colorscale=scale, cmin=0.0, cmax=float(m), showscale=False),
        dimensions=dims, labelangle=0, labelside="top"))
    fig.update_layout(template=TEMPLATE, height=520, margin=dict(l=60, r=60, t=110, b=40),
                      title=f"Front designs in parallel coordinates ({len(data)} designs; colour: z = "
                            + ", ".join(f"{z}" for z in zs) + " as in the other figures)")
    return fig


#: short labels of the constraints for the axis of the binding-constraint chart
_SHORT = {
    "eq291": "fillet fits (drive)", "eq292": "fillet fits (coast)", "eq293": "cutter tooth closes",
    "eq294": "cutter space closes", "eq295": "flat cutter tip", "eq296": "involute exists",
    "eq297": "α_d ≥ α_c", "eq68": "dual-flank distance", "eq298": "tip width TW",
    "eq299": "contact ratio CR", "eq300": "no interference", "eq301": "r'_p < r_a",
    "eq302_drive": "fillet meets involute (drive)", "eq302_coast": "fillet meets involute (coast)",
    "bc": "backlash check BC",
}


def _split_active(v):
    if is_missing(v):
        return []
    return [t.strip() for t in str(v).split(";") if t.strip() and t.strip().lower() != "nan"]


def active_fractions(pareto, teeth=None, tws=None):
    """Share of each group's front designs on which each constraint is active.

    Parameters
    ----------
    pareto : pandas.DataFrame
        ``pareto.csv`` rows; only ``front == "teeth"`` rows are counted. ``active_constraints``
        holds ``;``-joined constraint names (empty or NaN: none active).
    teeth, tws : list, optional
        Tooth counts (default: those in the frame) and ``tip_width_min`` values (a sweep when
        more than one: one group per (TW, z)).

    Returns
    -------
    (pandas.DataFrame, pandas.DataFrame, pandas.Series)
        Fractions and counts (index: group label, columns: constraint names in the order of
        :mod:`gearmodel.design.constraints`, then unknown names) and the front size per group.
    """
    front = _teeth_front(pareto)
    if "active_constraints" not in front.columns:
        raise KeyError("active_constraints")
    if teeth is None:
        teeth = sorted(int(z) for z in front["teeth"].dropna().unique())
    tws = tip_widths(front) if tws is None else tws
    rows, sizes = {}, {}
    for label, g, _, _ in _groups(front, teeth, tws):
        cnt = {}
        for v in g["active_constraints"]:
            for name in set(_split_active(v)):
                cnt[name] = cnt.get(name, 0) + 1
        rows[label], sizes[label] = cnt, len(g)
    names = {n for c in rows.values() for n in c}
    order = [n for n in EXPLICIT + IMPLICIT if n in names] + sorted(names - set(EXPLICIT + IMPLICIT))
    counts = pd.DataFrame([[rows[g].get(n, 0) for n in order] for g in rows],
                          index=list(rows), columns=order, dtype=int)
    size = pd.Series(sizes, dtype=int)
    frac = counts.div(size.where(size > 0, 1), axis=0) if len(order) else counts.astype(float)
    return frac, counts, size


def fig_active(pareto, teeth, tws, notes):
    import plotly.graph_objects as go

    front = _teeth_front(pareto)
    if front.empty:
        return None
    if "active_constraints" not in front.columns:
        notes.append("pareto.csv has no active_constraints column (written by newer runs).")
        return None
    frac, counts, size = active_fractions(pareto, teeth, tws)
    if frac.empty or frac.shape[1] == 0:
        notes.append("No constraint is active on any front design.")
        return None
    names = list(frac.columns)
    groups = list(frac.index)
    xt = [f"{n}<br>{_SHORT.get(n, '')}" for n in names]
    hover = [[f"{g}: {n}<br>{DESCRIPTIONS.get(n, 'unknown constraint')}<br>"
              f"active on {counts.loc[g, n]} of {size[g]} front designs ({100 * frac.loc[g, n]:.0f} %)"
              for n in names] for g in groups]
    text = [[f"{100 * frac.loc[g, n]:.0f}%<br>{counts.loc[g, n]}/{size[g]}" for n in names]
            for g in groups]
    fig = go.Figure(go.Heatmap(
        z=frac.to_numpy(dtype=float), x=xt, y=[f"{g} (n = {size[g]})" for g in groups],
        zmin=0.0, zmax=1.0, colorscale="Blues", text=text, texttemplate="%{text}",
        customdata=hover, hovertemplate="%{customdata}<extra></extra>",
        colorbar=dict(title="fraction", tickformat=".0%"), xgap=2, ygap=2))
    fig.update_layout(template=TEMPLATE, height=max(260, 160 + 48 * len(groups)),
                      title="Fraction of the front designs on which each constraint is active "
                            "(hover for the constraint)",
                      xaxis=dict(side="bottom", tickangle=0), yaxis=dict(autorange="reversed"))
    return fig


def mcdm_sweep(F, method="linear", n=21):
    """MCDM picks on the front ``F`` (m, 2) as the OF1 weight ``w`` goes from 0 to 1.

    Returns ``(w, index)``: ``n`` weights and the row of ``F`` that
    :func:`gearopt.search.mcdm.select` picks with weights ``(w, 1 - w)``.
    """
    F = np.atleast_2d(np.asarray(F, dtype=float))
    w = np.linspace(0.0, 1.0, int(n))
    idx = np.array([select(F, method, (wi, 1.0 - wi)).index for wi in w], dtype=int)
    return w, idx


def campaign_mcdm(campaign, notes):
    m = campaign.get("mcdm") if isinstance(campaign.get("mcdm"), dict) else {}
    method = str(m.get("method") or "linear")
    if method not in METHODS:
        notes.append(f"campaign.yaml: unknown mcdm.method {method!r}; the weight sweep uses 'linear'.")
        method = "linear"
    weights = m.get("weights", (0.5, 0.5))
    try:
        weights = tuple(float(v) for v in weights)
        if len(weights) != 2 or min(weights) < 0 or not sum(weights) > 0 or not all(map(math.isfinite, weights)):
            raise ValueError
    except (TypeError, ValueError):
        notes.append(f"campaign.yaml: mcdm.weights {weights!r} are not two weights >= 0; "
                     "the sweep marks (0.5, 0.5).")
        weights = (0.5, 0.5)
    return method, weights


def fig_mcdm(pareto, teeth, tws, method, weights):
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    front = _teeth_front(pareto)
    if front.empty:
        return None
    w0 = weights[0] / (weights[0] + weights[1])
    fig = make_subplots(rows=2, cols=1, shared_xaxes=True, vertical_spacing=0.08,
                        subplot_titles=("picked OF1 [%]", "picked OF2 [-]"))
    star_legend = True
    owner = []          # group label of each trace, for the dropdown
    moves = False       # does any pick change with the weight?
    for label, g, i, j in _groups(front, teeth, tws):
        g = g[np.isfinite(g[["of1", "of2"]].to_numpy(dtype=float)).all(axis=1)]
        if g.empty:
            continue
        owner += [label] * 4
        F = g[["of1", "of2"]].to_numpy(dtype=float)
        w, idx = mcdm_sweep(F, method)
        moves = moves or len(set(idx.tolist())) > 1
        own = select(F, method, weights).index
        for r, (col, scale, fmt) in enumerate(((0, 100.0, ".4f"), (1, 1.0, ".4f"))):
            fig.add_trace(go.Scatter(
                x=w, y=scale * F[idx, col], mode="lines+markers", name=label, legendgroup=label,
                showlegend=r == 0, line=dict(color=color(i), width=2, dash=_DASHES[j % len(_DASHES)],
                                             shape="hv"),
                marker=dict(size=5, color=color(i)),
                customdata=np.stack([idx, 100.0 * F[idx, 0], F[idx, 1]], axis=1),
                hovertemplate=(f"{label}<br>w(OF1) = %{{x:.2f}}<br>pick #%{{customdata[0]}}: "
                               "OF1 %{customdata[1]:.4f} %, OF2 %{customdata[2]:.4f}<extra></extra>")),
                row=r + 1, col=1)
            fig.add_trace(go.Scatter(
                x=[w0], y=[scale * F[own, col]], mode="markers", name="campaign weights",
                legendgroup="campaign", showlegend=star_legend,
                marker=dict(size=13, symbol="star", color="gold", line=dict(color="black", width=1)),
                hovertemplate=(f"{label}, campaign weights {weights}<br>%{{y:{fmt}}}<extra></extra>")),
                row=r + 1, col=1)
            star_legend = False
    if not fig.data or not moves:       # flat lines: nothing to show
        return None
    fig.add_vline(x=w0, line=dict(color="gray", dash="dash", width=1))
    shown = list(dict.fromkeys(owner))
    if len(shown) > 1:   # fronts of different z lie far apart: one at a time shows the steps
        for t, o in zip(fig.data, owner):
            t.visible = o == shown[0]
        buttons = [dict(label="all", method="restyle", args=[{"visible": [True] * len(owner)}])]
        buttons += [dict(label=g, method="restyle", args=[{"visible": [o == g for o in owner]}])
                     for g in shown]
        fig.update_layout(updatemenus=[dict(type="dropdown", buttons=buttons, x=1.0,
                                            xanchor="right", y=1.1, yanchor="top", active=1)])
    fig.update_xaxes(range=[-0.02, 1.02], row=1, col=1)
    fig.update_xaxes(title_text="weight of OF1, w (weights (w, 1 − w))", range=[-0.02, 1.02],
                     row=2, col=1)
    fig.update_yaxes(title_text="OF1 [%]", row=1, col=1)
    fig.update_yaxes(title_text="OF2 [-]", row=2, col=1)
    fig.update_layout(template=TEMPLATE, height=700,
                      title=f"MCDM pick ('{method}') against the OF1 weight; dashed line and stars: "
                            f"the campaign's weights ({weights[0]:g}, {weights[1]:g})")
    return fig
