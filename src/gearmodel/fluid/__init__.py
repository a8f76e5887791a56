"""Fluid model (Section 5.3): parameter sets, the static model with gas release and vapour, the
dynamic cavitation model (Eqs 181-186) and the tabulated properties used by the simulator."""

from gearmodel._exports import lazy_exports

#: public names of the sub-modules, imported on first use (no import cycles)
_EXPORTS = {
    "AIR_GAS_CONSTANT": "parameters",
    "CavitationConstants": "cavitation",
    "EQ186": "cavitation",
    "FLUIDS": "parameters",
    "Fluid": "parameters",
    "FluidProperties": "static",
    "MAX_PRESSURE": "parameters",
    "MIN_PRESSURE": "parameters",
    "TabulatedFluid": "table",
    "bulk_modulus": "static",
    "cavitation_rates": "cavitation",
    "density": "static",
    "dynamic_viscosity": "static",
    "effective_pressure": "static",
    "equilibrium_fractions": "cavitation",
    "equilibrium_gas_fraction": "cavitation",
    "gas_volume_fraction": "static",
    "get_fluid": "parameters",
    "kinematic_viscosity": "static",
    "liquid_bulk_modulus": "static",
    "liquid_density": "static",
    "mixture_bulk_modulus_dynamic": "cavitation",
    "mixture_density_dynamic": "cavitation",
    "properties": "static",
    "released_gas_share": "static",
    "speed_of_sound": "static",
    "speed_of_sound_dynamic": "cavitation",
    "total_gas_mass_fraction": "static",
}

__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
