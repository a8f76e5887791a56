"""The linearized ripple-source model of Chapter 7: the kinematic source S1 through its load
(:mod:`.kinematic`, Eqs 275-279), the pressurization source S2 (:mod:`.pressurization`, Eqs
280-288), the circuit elements (:mod:`.circuit`, Eqs 271-274), Fourier series
(:mod:`.spectrum`) and the decomposition of simulated ripple (:mod:`.decomposition`, Eqs
289-290)."""

from typing import TYPE_CHECKING

from gearmodel._exports import lazy_exports

if TYPE_CHECKING:  # the face's names, imported on first use (gearmodel._exports)
    from gearmodel.ripple.circuit import (
        Chain,
        capacitance,
        orifice_resistance,
        rc_impedance,
        rc_response,
    )
    from gearmodel.ripple.decomposition import (
        fit_pressurization,
        numerical_impedance,
        superposition_error,
    )
    from gearmodel.ripple.kinematic import (
        align_to,
        delivered_flow,
        delivered_ripple,
        groove_kinematic_flow,
        population_delivered_ripple,
    )
    from gearmodel.ripple.pressurization import (
        effective_resistance,
        eq270_volume,
        normalized_matrix,
        opening_onsets,
        orifice_pressurization,
        periodic_flow,
        phase_delay,
        pitch_periodic,
        pump_pressurization_flow,
        single_dc_flow,
        single_dc_modes,
        single_dc_pressures,
        time_constants,
    )
    from gearmodel.ripple.spectrum import (
        PeriodicPart,
        cosine_series,
        filtered,
        periodic_part,
        resample_periodic,
        synthesize,
    )

__getattr__, __dir__, __all__ = lazy_exports(__name__, __file__)
