"""Inputs of a simulation run: the operating point (speed and port pressures) and the solver
options (method, tolerances, revolution limits, periodicity test, orifice constants)."""


from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gearmodel.errors import InputError
from gearmodel.units import BAR


@dataclass(frozen=True)
class OperatingPoint:
    """Shaft speed and port pressures.

    Attributes
    ----------
    speed_rpm : float
        Shaft speed of gear 1 [rpm], > 0.
    outlet_pressure : float
        Absolute delivery pressure [Pa]: the source pressure of the VT circuit, the target
        mean delivery-line pressure of the RT circuit.
    inlet_pressure : float
        Absolute inlet (tank) pressure [Pa].
    """

    speed_rpm: float
    outlet_pressure: float
    inlet_pressure: float = 1.0 * BAR

    def __post_init__(self):
        for name, lo in (("speed_rpm", 0.0), ("outlet_pressure", 0.0), ("inlet_pressure", 0.0)):
            v = getattr(self, name)
            if not (np.isfinite(v) and v > lo):
                unit = "rpm" if name == "speed_rpm" else "Pa (absolute)"
                raise InputError(f"operating_point.{name} = {v}: allowed > {lo:g} {unit}")

    @classmethod
    def from_delta_p(cls, speed_rpm, delta_p_bar, inlet_bar=1.0):
        """Operating point from the pressure rise [bar] over an inlet pressure [bar abs]."""
        if not np.isfinite(delta_p_bar) or delta_p_bar < 0.0:
            raise InputError(f"operating_point.delta_p_bar = {delta_p_bar}: allowed >= 0 bar")
        return cls(float(speed_rpm), (inlet_bar + delta_p_bar) * BAR, inlet_bar * BAR)

    @property
    def omega(self):
        """Shaft speed [rad/s]."""
        return self.speed_rpm * 2.0 * np.pi / 60.0

    @property
    def delta_p(self):
        return self.outlet_pressure - self.inlet_pressure


@dataclass(frozen=True)
class SimulationOptions:
    """Solver and sub-model options.

    Attributes
    ----------
    cq_max, lambda_crit : float
        Discharge-coefficient law of Eq 178 (0.7 and 1000 in [1]).
    choking : bool
        Sonic limit of the orifices (Eqs 187-190).
    method : str
        ``solve_ivp`` method ("BDF", "LSODA", "Radau").
    rtol : float
        Relative tolerance; ``atol`` [Pa] the absolute one on the pressures, lowered to 1 % of
        the port pressure drop of the kinematic flow where that is smaller (see
        :func:`port_pressure_drop`: at a low pressure rise every port and groove flow is
        driven by that drop, about 1 kPa for Ref 2 at 1000 rpm, and a 200 Pa tolerance left
        the outlet flow as noise). The port-mass integrals get their own tolerance. BDF on
        the pressures does not conserve ``rho(p) V`` exactly; the error per step is
        ``V rho dp_err / K``, largest where the Table 11 fluid releases gas (``K`` = 3.7 MPa
        at 1 bar against 1.37 GPa at 2 bar): Ref 2 spur 2000 rpm / 200 bar, 440 steps, mass
        balance -1.03e-3 at rtol 1e-4 and -1.22e-3 at 5e-5 with 2e-5 of it stored (the
        pressure tolerance, not ``rtol``, limits it).
    max_revolutions, min_revolutions : int
        Bounds on the revolutions run to periodic steady state.
    periodic_tol : float
        Largest cycle-to-cycle change that counts as periodic: of the RMS over the revolution
        of every node's pressure change relative to its swing over the cycle (at least the
        pressure rise plus 1 bar; chambers only while they hold fluid), and of the mean outlet
        flow (relative).
    samples_per_revolution : int, optional
        Output samples per revolution; default :func:`output_samples` (a multiple of the
        geometry grid with samples at most 0.1 deg apart).
    cavitation : {"static", "dynamic"}
        ``static``: pressure-dependent fluid properties with gas release and vapour in
        equilibrium (Section 5.3, Eq 188). ``dynamic``: the vapour and free-gas mass fractions
        of every node are states that relax by Eqs 181-183 (constants of Eq 186) and are
        carried between nodes with the flow (upwind); density and bulk modulus by Eq 184.
    states : {"mass", "pressure"}
        ``mass`` (default): the excess node masses ``m - rho_ref V(t)`` are the integrated
        states and the pressures follow from ``p(m / V)``
        (:meth:`gearmodel.fluid.table.TabulatedFluid.pressure`); the flows cancel exactly
        between nodes, so the mass in the pump is conserved to the integration error of the
        known ``rho_ref V(t)`` (Ref 2 spur VT 2000 rpm / 200 bar: 4e-8 of the inlet mass per
        revolution against 1.0e-3 in the pressure form) at 7 % more time. ``pressure``:
        Eq 176 integrated in the pressures, which conserves mass only to the integration
        tolerance (see ``rtol``). The dynamic cavitation model and a fluid stiffer than
        :data:`gearmodel.simulation.model.MASS_FORM_MAX_K` (1e10 Pa, where the pressure
        form's mass error vanishes and the mass form stalls) always integrate pressures. A
        pump whose chambers empty (CCHGP parts:
        :data:`gearmodel.simulation.model.MASS_FORM_MIN_VOLUME`) integrates with ``mass``
        the log densities ``ln(rho / rho_ref)`` of the nodes instead: a node's mass error is
        then ``rho V d(ln rho)`` whatever its bulk modulus, where the pressure form's
        ``rho V dp / K`` grows 1e5-fold where gas is released.
    restriction_iterations : int
        RT circuit: the most revolutions over which the restriction area is sized for the
        mean delivery-line pressure target: the line is held at the target and the area
        scaled to the mean flow it takes, until the chambers repeat and the area has settled
        to ``periodic_tol / 4``; then the line is released and the area held. The run is
        periodic only with the line released. 0: the kinematic sizing, not corrected.
    max_evaluations : int
        Most right-hand-side evaluations of the ODE in one revolution (the Jacobian's columns
        are one vectorized evaluation). A revolution that needs more ends the run with a
        :class:`gearmodel.errors.SolverError` (a failed simulation, which a caller can treat
        as an infeasible design) instead of running on. The cost is bounded by a count, not
        a clock, so the same inputs fail or pass on every machine. Ref 2 spur, 2000 rpm,
        110 steps: about 2e4 evaluations per revolution (0.8 ms each); the default 1e6 is
        about 15 minutes.
    kernel : {"compiled", "numpy"}
        ``compiled`` (default): the right-hand side and its Jacobian as compiled loops
        (:mod:`gearmodel.simulation.kernels`) where the model allows it (fixed gears or
        micro-motion on a rigid casing, the lateral films on gears held axially, the static
        fluid model); the numpy model otherwise. ``numpy``: the numpy model always, with
        scikit-fem's assembly of the film forms (the reference the compiled kernels are
        checked against).
    """

    cq_max: float = 0.7
    lambda_crit: float = 1000.0
    choking: bool = True
    method: str = "BDF"
    rtol: float = 1e-4
    atol: float = 200.0
    max_revolutions: int = 40
    min_revolutions: int = 3
    periodic_tol: float = 2e-3
    samples_per_revolution: int | None = None
    restriction_iterations: int = 20
    cavitation: str = "static"
    states: str = "mass"
    max_evaluations: int = 1_000_000
    kernel: str = "compiled"

    def __post_init__(self):
        if self.cavitation not in ("static", "dynamic"):
            raise InputError(f"options.cavitation = {self.cavitation!r}: allowed 'static' or "
                             "'dynamic'")
        if self.states not in ("mass", "pressure"):
            raise InputError(f"options.states = {self.states!r}: allowed 'mass' or 'pressure'")
        if self.kernel not in ("compiled", "numpy"):
            raise InputError(f"options.kernel = {self.kernel!r}: allowed 'compiled' or 'numpy'")
        if self.method not in ("BDF", "LSODA", "Radau"):
            raise InputError(f"options.method = {self.method!r}: allowed BDF, LSODA, Radau")
        if not 0.0 < self.cq_max <= 1.0:
            raise InputError(f"options.cq_max = {self.cq_max}: allowed (0, 1]")
        if not self.lambda_crit > 0.0:
            raise InputError(f"options.lambda_crit = {self.lambda_crit}: allowed > 0")
        if not 1 <= self.min_revolutions <= self.max_revolutions:
            raise InputError("options.min_revolutions/max_revolutions: allowed "
                             "1 <= min_revolutions <= max_revolutions")
        if not (isinstance(self.max_evaluations, (int, np.integer))
                and self.max_evaluations >= 100):
            raise InputError(f"options.max_evaluations = {self.max_evaluations}: allowed an "
                             "integer >= 100")
        if not 0.0 < self.periodic_tol < 1.0:
            raise InputError(f"options.periodic_tol = {self.periodic_tol}: allowed (0, 1)")
