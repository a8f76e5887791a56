"""The linearized ripple-source model of Chapter 7: the kinematic source S1 through its load
(:mod:`.kinematic`, Eqs 275-279), the pressurization source S2 (:mod:`.pressurization`, Eqs
280-288), the circuit elements (:mod:`.circuit`, Eqs 271-274), Fourier series
(:mod:`.spectrum`) and the decomposition of simulated ripple (:mod:`.decomposition`, Eqs
289-290)."""

from gearmodel._exports import lazy_exports

_EXPORTS = {
    "Chain": "circuit",
    "capacitance": "circuit",
    "orifice_resistance": "circuit",
    "rc_impedance": "circuit",
    "rc_response": "circuit",
    "cosine_series": "spectrum",
    "filtered": "spectrum",
    "resample_periodic": "spectrum",
    "synthesize": "spectrum",
    "align_to": "kinematic",
    "delivered_flow": "kinematic",
    "delivered_ripple": "kinematic",
    "groove_kinematic_flow": "kinematic",
    "population_delivered_ripple": "kinematic",
    "effective_resistance": "pressurization",
    "normalized_matrix": "pressurization",
    "opening_onsets": "pressurization",
    "orifice_pressurization": "pressurization",
    "pitch_periodic": "pressurization",
    "periodic_flow": "pressurization",
    "phase_delay": "pressurization",
    "pump_pressurization_flow": "pressurization",
    "single_dc_flow": "pressurization",
    "single_dc_modes": "pressurization",
    "single_dc_pressures": "pressurization",
    "time_constants": "pressurization",
    "fit_pressurization": "decomposition",
    "numerical_impedance": "decomposition",
    "superposition_error": "decomposition",
}

__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
