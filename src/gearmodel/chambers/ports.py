"""Port overlay of the chamber model (Section 3.2.3): the inlet/outlet variable areas, the fixed
port areas and the total area per step (Rule 5)."""

from __future__ import annotations

import numpy as np
import shapely
from shapely.geometry import Point, Polygon, box

from gearmodel.chambers.openings import classify_openings
from gearmodel.chambers.placement import OVERLAY_GRID
from gearmodel.profiles.planar import rotation_matrix


def _ring_parts(poly):
    """Exterior and interior rings of a polygon (or multipolygon parts) as coordinate arrays."""
    out = []
    for p in shapely.get_parts(poly):
        out.append((np.asarray(p.exterior.coords), [np.asarray(r.coords) for r in p.interiors]))
    return out


def _rotated_poly(parts, theta, center):
    R = rotation_matrix(theta)
    c = np.asarray(center)
    polys = []
    for ext, holes in parts:
        polys.append(Polygon((ext - c) @ R.T + c, [(h - c) @ R.T + c for h in holes]))
    return polys[0] if len(polys) == 1 else shapely.MultiPolygon(polys)


def _rotate_many(poly, thetas, center):
    parts = _ring_parts(poly)
    return np.array([_rotated_poly(parts, t, center) for t in thetas], dtype=object)


def var_chunk(tasks, ctx):
    """Variable, fixed and total areas per step (Section 3.2.3, Rule 5).

    The sector of an undeformed DC is covered by that DC, so the variable areas lie in the
    sectors (undeformed shapes) of the deformed DCs: ``rest = U(deformed sectors) - gears -
    U(all DCs)``, with the gears clipped to the bounding box of those sectors. The fixed port
    areas are the casing discs minus the addendum regions, split at ``y = 0``.
    """
    g, ug, ah = ctx["g"], ctx["ug"], ctx["ah"]
    a, rc, ra = g.center_distance, g.casing_radius, g.outer_radius
    cas = shapely.union(Point(0, 0).buffer(rc, quad_segs=1024),
                        Point(a, 0).buffer(rc, quad_segs=1024))
    up = box(-2 * rc, 0.0, a + 2 * rc, 2 * rc)
    cas_up = cas.intersection(up).area
    cas_area = cas.area
    big = 10.0 * (a + rc)
    gear_area = float(shapely.area(Polygon(g.ring)))
    add_area = float(shapely.area(Polygon(ah)))
    lens_box = (a - ra - 1e-6, -ra, ra + 1e-6, ra)
    out = []
    for i, phi, items in tasks:
        G1, G2 = Polygon(g.gear1(phi)), Polygon(g.gear2(phi))
        sect, dcs, labels = [], [], []
        for psi, p1, p2, k in items:
            if p1 is None:
                dcs.append(Polygon(g.gear1(psi, ug)))
            else:
                dcs.append(p1)
                sect.append(Polygon(g.gear1(psi, ug)))
            if p2 is None:
                dcs.append(Polygon(g.gear2(psi, ug)))
            else:
                dcs.append(p2)
                sect.append(Polygon(g.gear2(psi, ug)))
            labels += [(k, 1), (k, 2)]
        vout = vin = 0.0
        out_parts, in_parts = [], []
        if g.repair_invalid:
            dcs = [d if d.is_valid else shapely.make_valid(d) for d in dcs]
        all_dcs = list(dcs)
        if sect:
            region = shapely.union_all(sect, grid_size=OVERLAY_GRID)
            xmin, ymin, xmax, ymax = region.bounds
            bx = (xmin - 1e-3, ymin - 1e-3, xmax + 1e-3, ymax + 1e-3)
            dcs = np.array(dcs, dtype=object)
            b = shapely.bounds(dcs)
            near = (b[:, 0] <= bx[2]) & (b[:, 2] >= bx[0]) & (b[:, 1] <= bx[3]) & (b[:, 3] >= bx[1])
            cover = shapely.union_all([shapely.clip_by_rect(G1, *bx), shapely.clip_by_rect(G2, *bx),
                                       *dcs[near]], grid_size=OVERLAY_GRID)
            rest = shapely.difference(region, cover, grid_size=OVERLAY_GRID)
            parts = shapely.get_parts(rest)
            if len(parts):
                ar = shapely.area(parts)
                cy = shapely.get_coordinates(shapely.centroid(parts))[:, 1]
                vout, vin = float(ar[cy > 0].sum()), float(ar[cy <= 0].sum())
                out_parts, in_parts = list(parts[cy > 0]), list(parts[cy <= 0])
        # fixed port areas: casing discs minus the addendum regions (tip lands included)
        A1, A2 = Polygon(g.gear1(phi, ah)), Polygon(g.gear2(phi, ah))
        lens = shapely.intersection(shapely.clip_by_rect(A1, *lens_box),
                                    shapely.clip_by_rect(A2, *lens_box))
        lens_up = shapely.clip_by_rect(lens, -big, 0.0, big, big).area
        a_up = (shapely.clip_by_rect(A1, -big, 0.0, big, big).area
                + shapely.clip_by_rect(A2, -big, 0.0, big, big).area - lens_up)
        a_all = 2.0 * add_area - lens.area
        fixed_out = cas_up - a_up
        fixed_in = (cas_area - cas_up) - (a_all - a_up)
        gear_lens = shapely.intersection(shapely.clip_by_rect(G1, *lens_box),
                                         shapely.clip_by_rect(G2, *lens_box)).area
        total = cas_area - (2.0 * gear_area - gear_lens)
        ops = classify_openings(g, G1, G2, all_dcs, labels, out_parts, in_parts)
        rows = [ops[(k, 1)][:2] + ops[(k, 2)][:2] + ops[(k, 1)][2:] + ops[(k, 2)][2:]
                for _, _, _, k in items]
        out.append(((vin, vout, fixed_in, fixed_out, total), rows))
    return out
