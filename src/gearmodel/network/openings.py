"""Opening connections of the lumped network, one builder per connection family (Tables 5-8):
the radial openings of involute tooth spaces (HV, LV, FG, CL), those of the CCHGP with its
upper and lower DCs (HV1-4, LV1-4, FG1-3, CL1-3, the booking switch BK and the axial VL), and
the relief-groove openings (HG, LG on the bushings, HS backflow grooves)."""

from __future__ import annotations

import numpy as np

__all__ = ["cchgp_openings", "groove_connections", "involute_openings"]


def involute_openings(b, table, dc, OUT, IN, prev):
    """HV, LV, FG and CL of every pair of an involute pump (Table 5), with the hydraulic
    diameters of Eqs 194-198 where the table has them."""
    H, z = table.width, table.teeth
    o = table.openings
    add = b.add
    hyd = table.hydraulic

    def dh(key, k):
        # Eqs 194-198 where the table has them (involute), else a rectangular slot
        return hyd[key][:, k] if key in hyd else None

    for k in range(z):
        d1, d2 = dc["V1"][k], dc["V2"][k]
        add("HV", f"HV1_{k}", d1, OUT, o["HV1"][:, k], H, dh("HV1", k))
        add("LV", f"LV1_{k}", d1, IN, o["LV1"][:, k], H, dh("LV1", k))
        add("HV", f"HV2_{k}", d2, OUT, o["HV2"][:, k], H, dh("HV2", k))
        add("LV", f"LV2_{k}", d2, IN, o["LV2"][:, k], H, dh("LV2", k))
        add("FG", f"FG_{k}", d1, d2, o["FG"][:, k], H, dh("FG", k))
        add("CL", f"CL_{k}", d1, dc["V2"][prev[k]], o["CL"][:, k], H, dh("CL", k))


def cchgp_openings(b, table, dc, clusters, OUT, IN, prev, vl_area=None):
    """The CCHGP openings of Table 7: the four DCs of a pair, the cross-port FG3/CL3 split at the
    sealing surfaces, the booking switch between the upper and lower node of a space, and the
    axial leakages VL1/VL2 (Section 5.5; ``vl_area`` overrides the table's)."""
    H = table.width
    o = table.openings
    add = b.add
    z = table.teeth
    f = table.flags
    for k in range(z):
        v1, v2, v3, v4 = (dc[c][k] for c in clusters)
        v2p, v4p = dc["V2"][prev[k]], dc["V4"][prev[k]]
        for j, v in zip((1, 2, 3, 4), (v1, v2, v3, v4)):
            add("HV", f"HV{j}_{k}", v, OUT, o[f"HV{j}"][:, k], H)
            add("LV", f"LV{j}_{k}", v, IN, o[f"LV{j}"][:, k], H)
        add("FG", f"FG1_{k}", v1, v2, o["FG1"][:, k], H)
        add("FG", f"FG2_{k}", v3, v4, o["FG2"][:, k], H)
        up = f["FG3_drive_upper"][:, k].astype(float)
        add("FG", f"FG3a_{k}", v1, v4, o["FG3"][:, k] * up, H)
        add("FG", f"FG3b_{k}", v3, v2, o["FG3"][:, k] * (1.0 - up), H)
        add("CL", f"CL1_{k}", v1, v2p, o["CL1"][:, k], H)
        add("CL", f"CL2_{k}", v3, v4p, o["CL2"][:, k], H)
        up = f["CL3_drive_upper"][:, k].astype(float)
        add("CL", f"CL3a_{k}", v1, v4p, o["CL3"][:, k] * up, H)
        add("CL", f"CL3b_{k}", v3, v2p, o["CL3"][:, k] * (1.0 - up), H)
    # a space with no sealing surface in the face is one chamber, booked as its upper DC
    # before the sealing surface arrives and as its lower DC after it has left; where the
    # booking moves the whole space from one node to the other (half a turn from the
    # engagement, inside the casing) the two nodes are joined by a port-size opening for
    # the two steps either side, so the fluid moves with its volume
    big = (table.outer_radius - table.root_radius) * H
    for key, (a_name, c_name) in (("up1", ("V1", "V3")), ("up2", ("V2", "V4"))):
        up_ = table.fractions[key]
        switch = np.abs(np.roll(up_, -1, axis=0) - up_) > 0.5
        near = np.zeros_like(switch)
        for sh in (-1, 0, 1, 2):
            near |= np.roll(switch, sh, axis=0)
        for k in range(z):
            if near[:, k].any():
                add("BK", f"BK{a_name}{c_name}_{k}", dc[a_name][k], dc[c_name][k],
                    big * near[:, k], H, np.sqrt(big) * near[:, k])
    vl = (table.vl["VL1"], table.vl["VL2"]) if vl_area is None else (
        np.broadcast_to(np.atleast_1d(vl_area)[0], (z,)),
        np.broadcast_to(np.atleast_1d(vl_area)[-1], (z,)))
    for k in range(z):
        for j, (a, c) in enumerate(((dc["V1"][k], dc["V3"][k]), (dc["V2"][k], dc["V4"][k]))):
            area = float(vl[j][k])
            add("VL", f"VL{j + 1}_{k}", a, c, area, max(np.sqrt(area), 1e-9))


def groove_connections(b, table, grooves, dc, OUT, IN):
    """Relief-groove openings (Eq 191): HG/LG of every space to the delivery/suction grooves and
    the HS backflow grooves between neighbouring spaces (Table 6)."""
    add = b.add
    z = table.teeth
    # HS (Table 6): a backflow groove joins space k and space k + 1 of one gear, opening
    # ``gearmodel.grooves.openings.backflow_openings`` [m^2], as a modified orifice
    nxt = np.roll(np.arange(z), -1)
    for hs, name in (("HS1", "V1"), ("HS2", "V2")):
        if hs in grooves and np.any(grooves[hs]):
            for k in range(z):
                add("HS", f"{hs}_{k}", dc[name][nxt[k]], dc[name][k], grooves[hs][:, k],
                    table.outer_radius - table.root_radius)
    for k in range(z):
        for g, node, tgt in (("HG1", dc["V1"][k], OUT), ("LG1", dc["V1"][k], IN),
                             ("HG2", dc["V2"][k], OUT), ("LG2", dc["V2"][k], IN)):
            if g in grooves:
                area = grooves[g][:, k]
                # a groove opening is a shallow slot: D_h from its area and the space
                # width scale (the radial tooth depth)
                add("HG" if g[0] == "H" else "LG", f"{g}_{k}", node, tgt, area,
                    table.outer_radius - table.root_radius)
