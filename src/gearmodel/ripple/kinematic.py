"""The kinematic flow-ripple source S1 and its response to the load (Section 7.2, Eqs 275-279).

The source is the analytical kinematic flow of Chapter 4 with relief-groove porting (Eq 128
with the delimiting point of Eq 137 or 147), written as a Fourier cosine series; every
harmonic is divided by the load impedance (Eq 278). Vectorized over populations of designs:
flows of shape ``(..., n)`` with loads of shape ``(...)``.
"""

from __future__ import annotations

import numpy as np

from gearmodel.chambers.helical import axial_average
from gearmodel.kinematics.analytic import flow_over_pitch
from gearmodel.kinematics.porting import groove_flow_over_pitch
from gearmodel.ripple.circuit import rc_impedance
from gearmodel.ripple.spectrum import filtered

__all__ = ["align_to", "delivered_flow", "delivered_ripple", "groove_kinematic_flow",
           "population_delivered_ripple"]


def delivered_flow(source, omega, capacitance=None, resistance=None, transfer=None):
    """Delivered flow of a kinematic source through its load (Eqs 275-279, Figure 190).

    Parameters
    ----------
    source : array_like (..., n)
        Source flow [m^3/s] sampled uniformly over one period of angular frequency ``omega``.
    omega : float
        Fundamental angular frequency [rad/s] of the samples (the shaft speed for a revolution,
        ``N`` times it for a pitch).
    capacitance, resistance : array_like (...), optional
        Pump capacitance ``C`` [m^3/Pa] (Eq 272) and load resistance ``R`` [Pa s/m^3]
        (Eq 274), one per design: the load of Eq 279.
    transfer : callable, optional
        Instead of ``C`` and ``R``: ``transfer(omega_k)`` giving the delivered flow per unit
        source flow at the harmonics (e.g. :meth:`gearmodel.ripple.circuit.Chain.transfer`).

    Returns
    -------
    ndarray (..., n)
        ``Q_out`` with harmonic ``k`` equal to ``Q_source,k / Z(k omega)``; the mean passes.
    """
    q = np.asarray(source, dtype=float)
    k = np.arange(1, q.shape[-1] // 2 + 1)
    w = k * float(omega)
    if transfer is not None:
        h = np.asarray(transfer(w))
    else:
        if capacitance is None or resistance is None:
            raise ValueError("delivered_flow needs capacitance and resistance, or transfer")
        c = np.asarray(capacitance, dtype=float)[..., None]
        r = np.asarray(resistance, dtype=float)[..., None]
        h = 1.0 / rc_impedance(w, c, r)
    return filtered(q, np.broadcast_to(h, q.shape[:-1] + (len(k),)))


def delivered_ripple(source, omega, capacitance, resistance):
    """Peak-to-peak and RMS [m^3/s] of the delivered kinematic ripple of a population.

    Parameters as :func:`delivered_flow`; returns ``(p2p, rms)`` of shape ``(...)``: the
    objective "delivered kinematic ripple under the load R, C" of a campaign.
    """
    q = delivered_flow(source, omega, capacitance, resistance)
    return np.ptp(q, axis=-1), np.std(q, axis=-1)


def population_delivered_ripple(outer_radius, pitch_radius, alpha_d, alpha_c, teeth, module,
                                width, speed, capacitance, resistance, dual_flank=True, n=256):
    """Delivered kinematic ripple of a population of designs under the load ``R, C``.

    Parameters
    ----------
    outer_radius, pitch_radius, alpha_d, alpha_c : array_like (P,)
        Per design [module units, rad] (e.g. the arrays of
        :class:`gearmodel.design.evaluation.InvoluteEvaluation`: ``outer_radius``,
        ``pitch_radius_dual_flank``; the pressure angles are ``X[:, 3:5]``).
    teeth : int
    module, width : float or array_like (P,)
        [m].
    speed : float
        Shaft speed [rad/s].
    capacitance, resistance : float or array_like (P,)
        The load of Eq 279 [m^3/Pa], [Pa s/m^3].
    dual_flank : bool
    n : int
        Samples per pitch.

    Returns
    -------
    p2p, rms : ndarray (P,)
        [m^3/s]: the kinematic flow of Eq 125 (connected porting) through the load, one
        vectorized call for the population (the campaign objective "delivered kinematic
        ripple under load R, C").
    """
    col = (lambda v: np.asarray(v, dtype=float).reshape(-1, 1))
    _, f = flow_over_pitch(col(outer_radius), col(pitch_radius), col(alpha_d), col(alpha_c),
                           int(teeth), dual_flank=dual_flank, n=int(n))
    m, b = col(module), col(width)
    q = f * m * m * b * float(speed)
    return delivered_ripple(q, int(teeth) * float(speed), np.ravel(capacitance),
                            np.ravel(resistance))


def groove_kinematic_flow(placement, outer_radius, teeth, alpha_d, alpha_c, module, width,
                          speed, rotation=0.0, n=2048):
    """Analytical kinematic flow over one revolution with Section 4.4 groove porting.

    Parameters
    ----------
    placement : GroovePlacement
        The grooves' placement (:func:`gearmodel.grooves.placement.section44_placement`): the
        contact mode, ``eta1``/``eta2``, ``CR_p``/``CR_s`` and the centre distance.
    outer_radius : float
        [module units].
    teeth : int
    alpha_d, alpha_c : float
        Drive and coast pressure angles [rad].
    module, width : float
        [m].
    speed : float
        Shaft speed [rad/s].
    rotation : float
        Helix rotation ``Theta`` [rad]: the transverse flow averaged over ``Theta`` (Eq 72),
        the flow of a helical pump whose every transverse slice switches port at its own
        phase. Lateral plates switch a helical space whole, at its mid-section's phase; the
        chamber model then gives the transverse flow (Ref 2 helical: 1.6697 L/min p2p at
        2000 rpm, as Ref 2 spur, against 0.166 averaged), so pass 0 for such a pump.
    n : int
        Samples per revolution (rounded up to a multiple of ``teeth``).

    Returns
    -------
    phase : ndarray (n,)
        Gear rotation [rad] over one revolution from the origin of Eq 137/147's phase.
    flow : ndarray (n,)
        [m^3/s].

    Notes
    -----
    Eq 128 with the delimiting point ``u`` of Eq 147 (dual flank) or Eq 137 (single flank):
    ``Q = m^2 b omega (r_a^2 - r_w^2 - u^2)`` in module units (Bonacini), ``r_w = a/2``.
    """
    z = int(teeth)
    per = max(int(np.ceil(n / z)), 8)
    dual = placement.contact == "dual"
    _, f = groove_flow_over_pitch(outer_radius, 0.5 * placement.center_distance, z, alpha_d,
                                  alpha_c, placement.cr_p, placement.cr_s if dual else None,
                                  placement.eta1, placement.eta2, dual_flank=dual, n=per)
    # the midpoint samples of one pitch, tiled over the revolution
    phase = (np.arange(z * per) + 0.5) * (2.0 * np.pi / (z * per))
    flow = np.tile(f, z)
    if rotation:
        flow = axial_average(flow, phase, float(rotation))
    return phase, flow * module * module * width * float(speed)


def align_to(reference, signal):
    """Circular shift (in samples) that best matches ``signal`` to ``reference`` (both
    uniform over one period, the same length): the argmax of their circular cross-
    correlation, refined by a parabola through its neighbours. Returns ``(shift, shifted)``
    with ``shifted[j] = signal(j - shift)`` by periodic linear interpolation (a spectral shift
    would ring at the flow's switching jumps)."""
    a = np.asarray(reference, dtype=float) - np.mean(reference)
    b = np.asarray(signal, dtype=float) - np.mean(signal)
    n = len(a)
    cc = np.fft.irfft(np.fft.rfft(a) * np.conj(np.fft.rfft(b)), n)
    j = int(np.argmax(cc))
    y0, y1, y2 = cc[(j - 1) % n], cc[j], cc[(j + 1) % n]
    den = y0 - 2.0 * y1 + y2
    frac = 0.5 * (y0 - y2) / den if den != 0.0 else 0.0
    shift = j + frac
    idx = np.arange(n, dtype=float)
    shifted = np.interp(idx - shift, idx, np.asarray(signal, dtype=float), period=n)
    return float(shift), shifted
