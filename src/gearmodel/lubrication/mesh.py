"""Triangle meshes of a gear's lateral face (Figure 119): the transverse outline minus the
shaft bore, in the gear's own (rotating) frame.

The mesher is written here on scipy's Delaunay triangulation and shapely (both already
dependencies, BSD licensed): the permissive Python meshers that install from a wheel either
bundle Shewchuk's Triangle, whose licence forbids commercial use (``triangle``, ``meshpy``),
or are GPL (``gmsh``, ``dmsh``), which an MIT package cannot require. A gear face is a simple
domain, a star around its centre with one hole, and the recipe below meshes it with
near-equilateral triangles:

1. the outline and the bore are resampled at a uniform spacing (the outline's corners, where
   the tip arc meets a flank, are kept);
2. a hexagonal lattice fills the inside, minus a band of 0.6 spacings along the boundary;
3. the Delaunay triangles whose centroids lie in the face are kept;
4. any boundary segment the triangulation did not recover has the lattice points near it
   removed and the face is triangulated again (the check is exact: every boundary segment
   must be a mesh edge, and the triangles' area must equal the polygon's).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import shapely

from gearmodel.errors import InputError

__all__ = ["MESH_SIZES", "FaceMesh", "face_mesh", "triangle_count"]

#: named mesh sizes of the YAML (``lateral.mesh``): target triangle counts
MESH_SIZES = {"coarse": 600, "medium": 2400, "fine": 9600}
MIN_TRIANGLES, MAX_TRIANGLES = 100, 200_000


@dataclasses.dataclass
class FaceMesh:
    """Triangulated gear face.

    Attributes
    ----------
    points : ndarray (N, 2)
        Node coordinates [m] in the gear frame.
    triangles : ndarray (M, 3)
        Counter-clockwise node indices.
    outer, inner : ndarray of int
        Boundary nodes on the gear outline and on the shaft bore.
    spacing : float
        Target edge length [m].
    area : float
        Area of the meshed face [m^2] (the resampled outline minus the bore polygon).
    """

    points: np.ndarray
    triangles: np.ndarray
    outer: np.ndarray
    inner: np.ndarray
    spacing: float
    area: float

    @property
    def n_triangles(self):
        return len(self.triangles)

    def min_angle(self):
        """Smallest interior angle of the triangles [rad]."""
        P = self.points[self.triangles]
        out = np.inf
        for i in range(3):
            a = P[:, (i + 1) % 3] - P[:, i]
            b = P[:, (i + 2) % 3] - P[:, i]
            cos = np.sum(a * b, axis=1) / (np.linalg.norm(a, axis=1) * np.linalg.norm(b, axis=1))
            out = min(out, float(np.min(np.arccos(np.clip(cos, -1.0, 1.0)))))
        return out


def triangle_count(mesh):
    """Target triangle count of ``lateral.mesh``: a name of :data:`MESH_SIZES` or an integer."""
    if isinstance(mesh, str) and mesh in MESH_SIZES:
        return MESH_SIZES[mesh]
    try:
        n = int(mesh)
    except (TypeError, ValueError):
        n = None
    if n is None or isinstance(mesh, bool) or not MIN_TRIANGLES <= n <= MAX_TRIANGLES:
        raise InputError(f"lateral.mesh = {mesh!r}: allowed {', '.join(MESH_SIZES)} or a triangle "
                         f"count in [{MIN_TRIANGLES}, {MAX_TRIANGLES}]")
    return n


def _resample(ring, spacing, corner=np.radians(20.0)):
    """Points along a closed ring ``(n, 2)`` (last point not repeated) at most ``spacing``
    apart, keeping the vertices where the ring turns by more than ``corner``."""
    pts = np.asarray(ring, dtype=float)
    if np.allclose(pts[0], pts[-1]):
        pts = pts[:-1]
    seg = np.roll(pts, -1, axis=0) - pts
    d_in = pts - np.roll(pts, 1, axis=0)
    cross = d_in[:, 0] * seg[:, 1] - d_in[:, 1] * seg[:, 0]
    turn = np.abs(np.arctan2(cross, np.sum(d_in * seg, axis=1)))
    keep = np.flatnonzero(turn > corner)
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(seg, axis=1))])
    total = s[-1]
    anchors = np.unique(np.concatenate([s[keep], [0.0, total]]))
    out = []
    for a, b in zip(anchors[:-1], anchors[1:]):
        n = max(int(np.ceil((b - a) / spacing - 1e-9)), 1)
        out.append(a + (b - a) * np.arange(n) / n)
    t = np.concatenate(out)
    closed = np.vstack([pts, pts[:1]])
    return np.column_stack([np.interp(t, s, closed[:, 0]), np.interp(t, s, closed[:, 1])])


def _hex_lattice(bounds, spacing):
    x0, y0, x1, y1 = bounds
    dy = spacing * np.sqrt(3.0) / 2.0
    ys = np.arange(y0, y1 + dy, dy)
    xs = np.arange(x0, x1 + spacing, spacing)
    X, Y = np.meshgrid(xs, ys)
    X = X + 0.5 * spacing * (np.arange(len(ys))[:, None] % 2)
    return np.column_stack([X.ravel(), Y.ravel()])


def face_mesh(outline, bore_radius, triangles=MESH_SIZES["medium"]):
    """Mesh of the face bounded by ``outline`` with the central bore removed.

    Parameters
    ----------
    outline : ndarray (n, 2)
        Closed gear outline [m] around the origin.
    bore_radius : float
        Shaft bore radius [m] (0 for a full face); must lie inside the outline.
    triangles : int
        Target number of triangles (the result is within about 15 %).

    Returns
    -------
    FaceMesh
    """
    ring = np.asarray(outline, dtype=float)
    poly = shapely.Polygon(ring)
    if not poly.is_valid or poly.area <= 0.0:
        raise InputError("lateral: the gear outline is not a simple polygon")
    rb = float(bore_radius)
    r_in = float(np.min(np.hypot(ring[:, 0], ring[:, 1])))
    if not 0.0 <= rb < r_in:
        raise InputError(f"lateral: shaft bore radius {rb * 1e3:g} mm: allowed [0, {r_in * 1e3:.4g}) "
                         "mm (inside the root circle)")
    area = poly.area - np.pi * rb ** 2
    h = float(np.sqrt(4.0 * area / (np.sqrt(3.0) * int(triangles))))
    # the face is the polygon of the resampled rings (the outline's own vertices closer than
    # the spacing are dropped; the area changes by the chord error, 0.2 % at 2400 triangles)
    outer = _resample(ring, h)
    if rb > 0.0:
        nb = max(int(np.ceil(2.0 * np.pi * rb / h)), 8)
        ang = 2.0 * np.pi * np.arange(nb) / nb
        inner = rb * np.column_stack([np.cos(ang), np.sin(ang)])
        face = shapely.Polygon(outer, [inner[::-1]])
    else:
        inner = np.zeros((0, 2))
        face = shapely.Polygon(outer)
    area = face.area
    lattice = _hex_lattice(poly.bounds, h)
    inside = shapely.contains_xy(face, lattice[:, 0], lattice[:, 1])
    lattice = lattice[inside]
    dist = shapely.distance(face.boundary, shapely.points(lattice))
    lattice = lattice[dist > 0.6 * h]
    nb_out, nb_in = len(outer), len(inner)
    segs = [np.column_stack([np.arange(nb_out), np.roll(np.arange(nb_out), -1)])]
    if nb_in:
        segs.append(nb_out + np.column_stack([np.arange(nb_in), np.roll(np.arange(nb_in), -1)]))
    segs = np.vstack(segs)
    from scipy.spatial import Delaunay     # here: half a second of every command's start-up

    for _ in range(6):
        pts = np.vstack([outer, inner, lattice])
        tri = Delaunay(pts).simplices
        c = pts[tri].mean(axis=1)
        tri = tri[shapely.contains_xy(face, c[:, 0], c[:, 1])]
        edges = np.sort(np.vstack([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]]), axis=1)
        have = set(map(tuple, np.unique(edges, axis=0)))
        missing = [s for s in np.sort(segs, axis=1) if tuple(s) not in have]
        if not missing:
            break
        mids = np.array([0.5 * (pts[a] + pts[b]) for a, b in missing])
        d = np.min(np.linalg.norm(lattice[:, None, :] - mids[None, :, :], axis=2), axis=1)
        lattice = lattice[d > 1.0 * h]
    else:
        raise InputError(f"lateral: the face mesh did not recover {len(missing)} boundary "
                         "segments; choose another lateral.mesh")
    # counter-clockwise triangles
    P = pts[tri]
    cross = ((P[:, 1, 0] - P[:, 0, 0]) * (P[:, 2, 1] - P[:, 0, 1])
             - (P[:, 1, 1] - P[:, 0, 1]) * (P[:, 2, 0] - P[:, 0, 0]))
    tri = np.where((cross < 0.0)[:, None], tri[:, [0, 2, 1]], tri)
    used = np.unique(tri)
    if len(used) != len(pts):       # lattice points left in no kept triangle
        remap = -np.ones(len(pts), dtype=int)
        remap[used] = np.arange(len(used))
        pts, tri = pts[used], remap[tri]
        outer_idx, inner_idx = remap[np.arange(nb_out)], remap[nb_out + np.arange(nb_in)]
    else:
        outer_idx, inner_idx = np.arange(nb_out), nb_out + np.arange(nb_in)
    mesh_area = 0.5 * float(np.sum(np.abs(cross)))
    if abs(mesh_area - area) > 1e-9 * area + 1e-6 * area:
        raise InputError(f"lateral: the face mesh covers {mesh_area:.6g} m^2 of {area:.6g}")
    return FaceMesh(pts, tri, outer_idx, inner_idx, h, float(area))
