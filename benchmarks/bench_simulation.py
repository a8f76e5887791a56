"""Seconds per simulated revolution of the lumped simulator (issue 4, must show 8).

python benchmarks/bench_simulation.py [--steps 440] [--revolutions 12] [--baseline]

Case: Ref 2 helical at 31.79 mm, 2000 rpm / 200 bar, restriction-termination circuit,
ISO VG 46 (Table 11), leakage on, maximum-delivery relief grooves (Section 4.4). Goal:
<= 10 s per revolution on one core (the dissertation's C++ lumped model: up to 5 minutes per
run). The geometry table is built first and not timed.

``--baseline`` also runs the same simulation with the fluid model evaluated directly at every
right-hand side (no property table, pressures as states) and prints the ratio: the baseline in
the same process. ``--forms`` runs it with the pressures as the states as well and prints the
cost of the default mass form (excess node masses as states, issue 14) against it.
"""
import argparse
import dataclasses
import time

import numpy as np

from gearmodel import fluid as fl
from gearmodel import grooves as gr
from gearmodel.chambers.table import involute_table
from gearmodel.data.design_files import load_design
from gearmodel.simulation import solver as sim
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
    r = sim.simulate(table, op, circuit="RT", grooves=grooves, options=opts)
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
    ap.add_argument("--steps", type=int, default=440)
    ap.add_argument("--revolutions", type=int, default=12)
    ap.add_argument("--baseline", action="store_true")
    ap.add_argument("--forms", action="store_true")
    args = ap.parse_args()
    p = dataclasses.replace(load_design("ref2-helical"), center_distance=31.79e-3)
    t = time.perf_counter()
    table = involute_table(p, n_steps=args.steps, casing_radius=19.36e-3, n_jobs=2)
    layout = gr.helical_section44_layout(p, table.rotation, eta=0.0)
    g = gr.lateral_openings(table, layout).as_dict(p.module)
    print(f"geometry table: {time.perf_counter() - t:.1f} s ({args.steps} steps, "
          f"{table.contact_mode}, {table.displacement * 1e6:.4f} cc/rev)")
    fast = run(table, g, args.revolutions, "tabulated")
    print(f"goal <= 10 s/rev: {'met' if fast <= 10.0 else 'NOT met'} "
          f"({fast / 10.0:.2f} of the budget)")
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
