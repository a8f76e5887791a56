"""Seconds per simulated revolution of the lumped simulator.

python benchmarks/bench_simulation.py [--design ref2-helical|ref2-spur] [--steps N]
    [--revolutions 12] [--baseline] [--forms] [--fixes]

Case: Ref 2 helical (or spur) at 31.79 mm, 2000 rpm / 200 bar, restriction-termination
circuit, ISO VG 46 (Table 11), leakage on, maximum-delivery relief grooves (Section 4.4), on
the simulator's default grid (``simulation_steps``: 1452 for Ref 2) unless ``--steps``. Goal:
<= 10 s per revolution on one core (the dissertation's C++ lumped model: up to 5 minutes per
run). The geometry table is built first and timed separately.

``--baseline`` also runs the same simulation with the fluid model evaluated directly at every
right-hand side (no property table, pressures as states) and prints the ratio: the baseline in
the same process. ``--forms`` runs it with the pressures as the states as well and prints the
cost of the default mass form (excess node masses as states) against it.
``--fixes`` runs it once more without the issue-14 treatment of the openings inside a cell
(the Rule 2 switch steps of ``switch_cells`` and the onset/closing laws of ``opening_ramps``;
the openings are then the monotone cubic of the grid alone) and prints what they cost; with
``--design ref2-spur`` it includes the switch (helical pumps have none).
"""
import argparse
import dataclasses
import time

import numpy as np

from gearmodel import fluid as fl
from gearmodel import grooves as gr
from gearmodel.chambers.table import involute_table, simulation_steps
from gearmodel.data.design_files import load_design
from gearmodel.network import builder as nb
from gearmodel.network import network as nw
from gearmodel.simulation import solver as sim
from gearmodel.simulation.inputs import Conditions, Pump
from gearmodel.simulation.options import OperatingPoint, SimulationOptions


class DirectFluid:
    """The fluid model called directly (the interface of ``TabulatedFluid``)."""

    def __init__(self, fluid, **_):
        self.f = fluid

    def state(self, p):
        return fl.density(self.f, p), fl.bulk_modulus(self.f, p), fl.kinematic_viscosity(self.f, p)

    def density(self, p):
        return fl.density(self.f, p)

    def gas_volume_fraction(self, p):
        return fl.gas_volume_fraction(self.f, p)


def run(table, grooves, revolutions, label, states="mass"):
    op = OperatingPoint.from_delta_p(2000.0, 200.0)
    opts = SimulationOptions(max_revolutions=revolutions, min_revolutions=revolutions,
                             states=states)
    t = time.perf_counter()
    r = sim.simulate(Pump(table, grooves=grooves), Conditions(op, circuit="RT"), options=opts)
    s = (time.perf_counter() - t) / revolutions
    m = r.metrics
    print(f"{label:>10}: {s:7.2f} s/rev  eta_v {m['volumetric_efficiency']:.4f}  "
          f"flow ripple {m['flow_ripple_p2p_lpm']:.2f} L/min p2p  "
          f"pressure ripple {m['pressure_ripple_p2p_bar']:.2f} bar p2p  "
          f"delivery {m['mean_delivery_pressure_bar']:.1f} bar  "
          f"mass balance {m['mass_balance_error']:.1e}")
    return s


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--design", default="ref2-helical", choices=("ref2-helical", "ref2-spur"))
    ap.add_argument("--steps", type=int, default=None)
    ap.add_argument("--revolutions", type=int, default=12)
    ap.add_argument("--baseline", action="store_true")
    ap.add_argument("--forms", action="store_true")
    ap.add_argument("--fixes", action="store_true")
    args = ap.parse_args()
    p = dataclasses.replace(load_design(args.design), center_distance=31.79e-3)
    steps = simulation_steps(p.teeth) if args.steps is None else args.steps
    t = time.perf_counter()
    table = involute_table(p, n_steps=steps, casing_radius=19.36e-3, n_jobs=2)
    if p.helix_angle:
        layout = gr.helical_section44_layout(p, table.rotation, eta=0.0)
    else:
        layout = gr.section44_layout(p, eta=0.0)
    g = gr.lateral_openings(table, layout).as_dict(p.module)
    print(f"{args.design} geometry table: {time.perf_counter() - t:.1f} s ({steps} steps, "
          f"{table.contact_mode}, {table.displacement * 1e6:.4f} cc/rev)")
    fast = run(table, g, args.revolutions, "tabulated")
    print(f"goal <= 10 s/rev: {'met' if fast <= 10.0 else 'NOT met'} "
          f"({fast / 10.0:.2f} of the budget)")
    if args.fixes:
        cells, ramps = nb.switch_cells, nw.opening_ramps
        nb.switch_cells = lambda *a, **k: None
        nw.opening_ramps = lambda f: tuple(np.full(np.shape(f), np.nan) for _ in range(4))
        try:
            plain = run(table, g, args.revolutions, "grid only")
        finally:
            nb.switch_cells, nw.opening_ramps = cells, ramps
        print(f"cost of the in-cell openings (switch steps, onset laws): {fast / plain:.2f}x")
    press = None
    if args.forms or args.baseline:
        press = run(table, g, args.revolutions, "pressure", states="pressure")
        print(f"cost of the mass form: {fast / press:.2f}x the pressure form")
    if args.baseline:
        orig = sim.TabulatedFluid
        sim.TabulatedFluid = DirectFluid
        try:
            slow = run(table, g, args.revolutions, "direct", states="pressure")
        finally:
            sim.TabulatedFluid = orig
        print(f"speed-up of the property table: {slow / press:.2f}x")
    return np.isfinite(fast)


if __name__ == "__main__":
    main()
