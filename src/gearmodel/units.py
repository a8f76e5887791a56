"""Unit factors of the edges (YAML, CLI, reports): multiply a value in the named unit by the
factor for SI, divide an SI value by it for the named unit. Inside the model everything is SI
(or module units where the dissertation normalises) and radians."""

BAR = 1e5            #: Pa per bar
MM = 1e-3            #: m per mm
UM = 1e-6            #: m per micrometre
MM2 = 1e-6           #: m^2 per mm^2
CC = 1e-6            #: m^3 per cm^3 (cc)
LPM_PER_M3S = 60e3   #: L/min per m^3/s (multiply an SI flow by it for L/min)
RPM = 2.0 * 3.141592653589793 / 60.0   #: rad/s per rpm
