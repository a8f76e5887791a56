"""Fluid model (Section 5.3): parameter sets, the static model with gas release and vapour, the
dynamic cavitation model (Eqs 181-186) and the tabulated properties used by the simulator."""

from typing import TYPE_CHECKING

from gearmodel._exports import lazy_exports

if TYPE_CHECKING:  # the face's names, imported on first use (gearmodel._exports)
    from gearmodel.fluid.cavitation import (
        EQ186,
        CavitationConstants,
        cavitation_rates,
        equilibrium_fractions,
        equilibrium_gas_fraction,
        mixture_bulk_modulus_dynamic,
        mixture_density_dynamic,
        speed_of_sound_dynamic,
    )
    from gearmodel.fluid.parameters import (
        AIR_GAS_CONSTANT,
        FLUIDS,
        MAX_PRESSURE,
        MIN_PRESSURE,
        Fluid,
        get_fluid,
    )
    from gearmodel.fluid.static import (
        FluidProperties,
        bulk_modulus,
        density,
        dynamic_viscosity,
        effective_pressure,
        gas_volume_fraction,
        kinematic_viscosity,
        liquid_bulk_modulus,
        liquid_density,
        properties,
        released_gas_share,
        speed_of_sound,
        total_gas_mass_fraction,
    )
    from gearmodel.fluid.table import TabulatedFluid

__getattr__, __dir__, __all__ = lazy_exports(__name__, __file__)
