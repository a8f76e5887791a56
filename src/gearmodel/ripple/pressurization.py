"""The pressurization flow-ripple source S2 (Section 7.3.1, Eqs 280-288).

A tooth space reaching the delivery at the suction pressure is pressurized by a pulse of flow
back from the delivery (Figure 183). In the single-DC problem (Figure 194) the space is the
capacitance ``C1`` at ``p_low``, joined through the effective resistance ``R1`` of its opening
to the delivery volume ``C2`` at ``p_high``, which discharges through ``R2`` into the load at
``p_high``. The delivered ripple of one pressurization is ``Q2(t)``; a gear repeats it every
pitch (Eq 287) and the second gear with the phase delay of the meshing (Eq 288).

References
----------
[1] The dissertation shipped as the project reference, Chapter 7.
"""

from __future__ import annotations

import numpy as np

from gearmodel.chambers.openings import _space_arc_angles

__all__ = [
    "effective_resistance",
    "eq270_volume",
    "normalized_matrix",
    "opening_onsets",
    "orifice_pressurization",
    "periodic_flow",
    "phase_delay",
    "pitch_periodic",
    "pump_pressurization_flow",
    "single_dc_flow",
    "single_dc_modes",
    "single_dc_pressures",
    "time_constants",
]


def eq270_volume(displacement, rho_low, rho_high):
    """Volume of delivered fluid per revolution that pressurizes the displaced fluid (Eq 270).

    ``Q_Sk / n = V (1 - rho_low / rho_high)``: the displacement ``V`` taken in at the density
    ``rho_low`` is compressed to ``rho_high`` by flow lent from the delivery, ``V dp / K`` to
    first order in ``dp / K`` (Eq 270 with the secant bulk modulus
    ``K = rho_high dp / (rho_high - rho_low)`` of the fluid model).

    Parameters
    ----------
    displacement : float
        The pump's kinematic displacement per revolution [m^3] (Eq 270's ``V``; not the
        tooth-space volumes ``2 N V_ts``, which count the dead volume at the mesh too).
    rho_low, rho_high : float
        Densities at the suction and the delivery [kg/m^3].

    Returns
    -------
    float
        [m^3 per revolution]; times the shaft speed [rev/s] the mean flow of Eq 270. The
        ripple-source model (``eq270_mean_lpm``) and the simulator's deficit budget
        (``compression``, as a fraction of ``V``) both take it.
    """
    return float(displacement) * (1.0 - float(rho_low) / float(rho_high))


def normalized_matrix(c_ratio, r_ratio):
    """The matrix of the normalized single-DC system (Eq 282).

    Parameters
    ----------
    c_ratio, r_ratio : array_like
        ``C = C1 / C2`` and ``R = R1 / R2`` (Eq 284).

    Returns
    -------
    ndarray (..., 2, 2)
        ``[[-1, 1], [C, -C (1 + R)]]``: ``d(p1*, p2*)/dt* = M (p1*, p2*)`` with
        ``p* = (p - p_high) / (p_high - p_low)`` and ``t* = t / (R1 C1)``.

    Notes
    -----
    Eq 280 of [1] reads ``dp2/dt = (Q2 - Q1) / C2``; the correct form is
    ``dp2/dt = (Q1 - Q2) / C2``: with ``Q1 = (p1 - p2) / R1`` and ``Q2 = (p2 - p0) / R2``
    (Eq 281) node 2 gains ``Q1`` from the space and loses ``Q2`` to the load. Only that sign
    gives the matrix of Eq 282 and the time constants of Eq 285 (and a stable system).
    """
    c = np.asarray(c_ratio, dtype=float)
    r = np.asarray(r_ratio, dtype=float)
    c, r = np.broadcast_arrays(c, r)
    m = np.empty(c.shape + (2, 2))
    m[..., 0, 0] = -1.0
    m[..., 0, 1] = 1.0
    m[..., 1, 0] = c
    m[..., 1, 1] = -c * (1.0 + r)
    return m


def time_constants(c_ratio, r_ratio):
    """Normalized time constants ``tau1*, tau2*`` of the single-DC system (Eq 285).

    Returns
    -------
    tau1, tau2 : ndarray
        ``2 / (1 + C + R C -/+ sqrt((1 + C + R C)^2 - 4 R C))``, in units of ``R1 C1``
        (``tau1 >= tau2``): ``-1/tau`` are the eigenvalues of :func:`normalized_matrix`.
        ``tau1 -> 1`` (``R1 C1``) for a stiff delivery (``R -> inf``, the VT circuit),
        ``tau1 -> 1 / (R C)`` (``R2 C2``) for a soft one (``R C << 1``, RT).
    """
    c = np.asarray(c_ratio, dtype=float)
    r = np.asarray(r_ratio, dtype=float)
    s = 1.0 + c + r * c
    root = np.sqrt(np.maximum(s * s - 4.0 * r * c, 0.0))
    # the small root in the stable form 4RC / (s + root) (no cancellation)
    return (s + root) / (2.0 * r * c), 2.0 / (s + root)


def single_dc_modes(r1, c1, r2, c2):
    """``Q2(t) / (p_high - p_low) = sum_m amplitude_m exp(rate_m t)`` of one pressurization.

    Parameters
    ----------
    r1, c1, r2, c2 : array_like
        [Pa s/m^3], [m^3/Pa] of Figure 194.

    Returns
    -------
    rates : ndarray (..., 2)
        ``-1 / tau1``, ``-1 / tau2`` [1/s] (Eq 285 times ``R1 C1``).
    amplitudes : ndarray (..., 2)
        [m^3/(s Pa)].

    Notes
    -----
    With the initial condition of Eq 283 (``p1* = -1``, ``p2* = 0``; ERRATA E38: ``t*``)
    ``p2*(t*) = -C (e^{l1 t*} - e^{l2 t*}) / (l1 - l2)`` with ``l_i = -1 / tau_i*``: it starts
    at 0 with slope ``C p1* = -C`` (the second row of Eq 282). ``Q2 = p2* dp / R2`` (Eq 281)
    is negative: the delivery lends the flow that pressurizes the space. Its integral is
    ``-C1 dp`` (node 2 returns to ``p_high``).
    """
    r1, c1, r2, c2 = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (r1, c1, r2, c2)))
    c, r = c1 / c2, r1 / r2
    t1, t2 = time_constants(c, r)
    l1, l2 = -1.0 / t1, -1.0 / t2
    a = -c / ((l1 - l2) * r2)
    scale = 1.0 / (r1 * c1)
    return np.stack([l1 * scale, l2 * scale], axis=-1), np.stack([a, -a], axis=-1)


def single_dc_pressures(t, r1, c1, r2, c2):
    """Normalized pressures ``p1*``, ``p2*`` (Eq 284) of the single-DC problem at ``t >= 0``
    [s] (Eqs 282-283 in closed form)."""
    c, r = c1 / c2, r1 / r2
    t1, t2 = time_constants(c, r)
    l1, l2 = -1.0 / t1, -1.0 / t2
    ts = np.asarray(t, dtype=float) / (r1 * c1)
    e1, e2 = np.exp(l1 * ts), np.exp(l2 * ts)
    p2 = -c * (e1 - e2) / (l1 - l2)
    dp2 = -c * (l1 * e1 - l2 * e2) / (l1 - l2)
    return dp2 / c + (1.0 + r) * p2, p2


def single_dc_flow(t, r1, c1, r2, c2, delta_p):
    """Delivered flow ``Q2(t)`` [m^3/s] of one single-DC pressurization starting at ``t = 0``
    (0 before), Eqs 280-285."""
    rates, amps = single_dc_modes(r1, c1, r2, c2)
    ts = np.asarray(t, dtype=float)
    q = sum(amps[..., m] * np.exp(rates[..., m] * np.maximum(ts, 0.0)) for m in range(2))
    return np.where(ts >= 0.0, q * delta_p, 0.0)


def periodic_flow(t, rates, amplitudes, period, onset=0.0):
    """``sum_j Q(t - onset - j T)`` over all earlier pressurizations, one every ``period``
    ``T``, of a response ``Q(s) = sum_m amplitudes_m exp(rates_m s)`` (``s >= 0``).

    Notes
    -----
    Eq 287 of [1] sums ``N`` copies shifted by one pitch over the revolution; here every
    earlier pressurization counts, in closed form per mode:
    ``sum_j exp(l (s + j T)) = exp(l s) / (1 - exp(l T))`` with ``s = (t - onset) mod T``.
    The two agree when the response has died out within a revolution (``tau1 << 60/n``); the
    closed form stays periodic when it has not (a soft RT delivery).
    """
    s = np.mod(np.asarray(t, dtype=float) - onset, period)
    out = np.zeros(np.shape(s))
    for lam, amp in zip(np.ravel(rates), np.ravel(amplitudes), strict=True):
        out = out + amp * np.exp(lam * s) / (1.0 - np.exp(lam * period))
    return out


def pump_pressurization_flow(t, rates, amplitudes, teeth, omega, onsets):
    """The pressurization ripple of both gears (Eqs 287-288) [m^3/s].

    Parameters
    ----------
    t : array_like
        [s].
    rates, amplitudes : array_like
        One pressurization's delivered flow in modes (:func:`single_dc_modes` times the
        pressure rise, or :meth:`gearmodel.ripple.circuit.Chain.modes`).
    teeth : int
    omega : float
        Shaft speed [rad/s]; the pitch period is ``2 pi / (N omega)``.
    onsets : (float, float)
        Instants [s] at which a gear-1 and a gear-2 space start their pressurization; their
        difference is the phase delay ``Delta T = Delta phi / omega`` of Eq 288.
    """
    period = 2.0 * np.pi / (int(teeth) * float(omega))
    return sum(periodic_flow(t, rates, amplitudes, period, on) for on in onsets)


def phase_delay(geometry):
    """Phase delay ``Delta phi`` [rad] between the pressurizations of gear 1 and gear 2
    (Eq 288), from the meshing geometry.

    Parameters
    ----------
    geometry : ChamberGeometry
        The pair placed for the chamber model
        (:meth:`gearmodel.chambers.placement.ChamberGeometry.from_pair`).

    Returns
    -------
    float
        The gear-1 rotation from the instant a gear-1 tooth space opens to the delivery
        through its radial passage (its addendum arc entering the delivery opening sector at
        the casing edge) to the instant the next gear-2 space does, in ``[0, 2 pi / N)``.

    Notes
    -----
    The space arc of gear 1 spans ``[t_lo, t_hi] - psi`` at its centre and that of gear 2
    ``[-t_hi, -t_lo] - psi - phase`` (from ``-x``, upwards), where ``phase`` places gear 2
    (the point reflection of gear 1 turned by ``phase``; single flank: lagging by half the
    angular backlash so that the drive flanks touch). Both arcs reach the casing edge ``oa``
    when ``psi1 = t_lo - oa`` and ``psi2 = -t_hi - phase - oa``, so
    ``Delta phi = -(t_lo + t_hi) - phase (mod 2 pi / N)``, independent of ``oa`` for ports
    symmetric about the line of centres. [1] prints 9.338 deg for Ref 1 at 33.36 mm
    without its definition; this one gives 9.3375 deg. Symmetric gears in dual-flank
    contact give half a pitch.
    """
    lo, hi = _space_arc_angles(geometry)
    pitch = 2.0 * np.pi / geometry.teeth
    return float(np.mod(-(lo + hi) - geometry.phase, pitch))


def opening_onsets(phi, area):
    """Angles at which each column of ``area`` (an opening over one revolution on the uniform
    grid ``phi``) becomes non-zero, interpolated between grid points.

    The first non-zero sample after a zero one is extrapolated linearly back to zero with the
    next sample (openings grow from zero at a finite rate). Returns an array of the onset of
    each column [rad, in ``[0, 2 pi)``] (NaN for a column that never opens or never closes).
    """
    a = np.asarray(area, dtype=float)
    a = a.reshape(len(phi), -1)
    h = 2.0 * np.pi / len(phi)
    out = np.full(a.shape[1], np.nan)
    for j in range(a.shape[1]):
        on = a[:, j] > 0.0
        starts = np.flatnonzero(on & ~np.roll(on, 1))
        if starts.size == 0:
            continue
        i = int(starts[0])
        a1, a2 = a[i, j], a[(i + 1) % len(phi), j]
        back = a1 / (a2 - a1) if a2 > a1 else 0.0
        out[j] = np.mod(phi[i] - min(back, 1.0) * h, 2.0 * np.pi)
    return out


def effective_resistance(area_after_onset, step, c1, delta_p, density, cq, refine=16):
    """Effective resistance ``R1`` [Pa s/m^3] and delay [s] of a space's opening to the
    delivery.

    Parameters
    ----------
    area_after_onset : array_like
        Opening area [m^2] at ``step`` intervals from the onset of the pressurization (the
        last value holds on; linear in between).
    step : float
        Time step [s] of those samples.
    c1 : float
        The space's capacitance [m^3/Pa].
    delta_p : float
        Pressure rise [Pa].
    density : float
        [kg/m^3].
    cq : float
        Discharge coefficient of the opening.
    refine : int
        Sub-steps per sample of the quadrature.

    Returns
    -------
    r1 : float
        ``sigma / C1``.
    delay : float
        ``t_mean - sigma`` [s]: a single-DC response (into a stiff delivery, ``tau = R1 C1``)
        that starts ``delay`` after the onset has the mean time ``t_mean`` and the spread
        ``sigma`` of the orifice pressurization through the opening.

    Notes
    -----
    Through an orifice (Eq 273) into a stiff delivery the pressure deficit ``x = p_high - p1``
    of the space obeys ``C1 dx/dt = -c_q A(t) sqrt(2 x / rho)``, so ``sqrt(x)`` falls by
    ``c_q sqrt(2/rho) / (2 C1)`` times the opened area-time ``int A dt``: exact for any
    opening history. ``1 - x/dp`` is the fraction of the charge received, whose mean time
    and variance the delayed exponential matches (mean ``d + tau``, variance ``tau^2``).
    A constant opening gives ``R1 = sqrt(rho dp) / (3 c_q A)`` and ``d = 0.098 t_f``
    (``t_f = C1 sqrt(2 rho dp) / (c_q A)``, when it ends). Eq 274's tangent resistance at
    the mean flow of the same pressurization, ``sqrt(rho dp) / (c_q A)``, would be three
    times slower: it describes small flow changes about a mean, not a discharge from the
    full pressure difference.
    """
    a = np.clip(np.asarray(area_after_onset, dtype=float), 0.0, None)
    if not np.any(a > 0.0):
        raise ValueError("no effective resistance: the opening never opens")
    k = cq * np.sqrt(2.0 / density) / (2.0 * c1)
    s0 = np.sqrt(delta_p)
    n = len(a)
    t = np.arange(n) * step
    need = s0 / k                                # area-time that completes the charge
    cum_s = np.concatenate([[0.0], np.cumsum(0.5 * (a[1:] + a[:-1]) * step)])
    if cum_s[-1] < need:
        if a[-1] <= 0.0:
            raise ValueError("no effective resistance: the opening closes before the space "
                             "is pressurized")
        extra = (need - cum_s[-1]) / a[-1]
        t = np.append(t, t[-1] + extra)
        a = np.append(a, a[-1])
    tf = np.linspace(0.0, t[-1], (len(t) - 1) * int(refine) + 1)
    af = np.interp(tf, t, a)
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (af[1:] + af[:-1]) * np.diff(tf))])
    rest = np.clip(1.0 - cum / need, 0.0, None) ** 2       # x / dp
    mean = float(np.trapezoid(rest, tf))
    second = float(np.trapezoid(2.0 * tf * rest, tf))
    sigma = float(np.sqrt(max(second - mean * mean, 0.0)))
    if not sigma > 0.0:
        raise ValueError("no effective resistance: the pressurization has no duration")
    return sigma / c1, mean - sigma


def orifice_pressurization(area_after_onset, step, c1, delta_p, density, cq, refine=16):
    """Flow [m^3/s] into a space pressurized through an orifice (Eq 273) from a stiff
    delivery: the single-DC problem of Figure 194 with the opening's own law instead of a
    linear ``R1``.

    Parameters
    ----------
    area_after_onset, step, c1, delta_p, density, cq, refine
        As :func:`effective_resistance`.

    Returns
    -------
    t : ndarray (m,)
        [s] from the onset, until the space is at the delivery pressure.
    flow : ndarray (m,)
        ``-C1 dx/dt`` with ``x = p_high - p1`` (negative: taken from the delivery); its
        integral is ``-C1 dp``.

    Notes
    -----
    ``sqrt(x)`` falls by ``c_q sqrt(2/rho) / (2 C1)`` times ``int A dt`` (see
    :func:`effective_resistance`), so ``flow = -c_q A sqrt(2 x / rho)``, exact for any
    opening history; the area is linear between its samples.
    """
    a = np.clip(np.asarray(area_after_onset, dtype=float), 0.0, None)
    if not np.any(a > 0.0):
        raise ValueError("the opening never opens")
    k = cq * np.sqrt(2.0 / density) / (2.0 * c1)
    need = np.sqrt(delta_p) / k
    t = np.arange(len(a)) * step
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (a[1:] + a[:-1]) * step)])
    if cum[-1] < need:
        if a[-1] <= 0.0:
            raise ValueError("the opening closes before the space is pressurized")
        t = np.append(t, t[-1] + (need - cum[-1]) / a[-1])
        a = np.append(a, a[-1])
        cum = np.append(cum, need)
    end = min(int(np.searchsorted(cum, need)) + 1, len(t))
    tf = np.linspace(0.0, t[end - 1], (end - 1) * int(refine) + 1)
    af = np.interp(tf, t[:end], a[:end])
    cf = np.concatenate([[0.0], np.cumsum(0.5 * (af[1:] + af[:-1]) * np.diff(tf))])
    root = np.clip(1.0 - cf / need, 0.0, None)           # sqrt(x / dp)
    return tf, -cq * af * np.sqrt(2.0 * delta_p / density) * root


def pitch_periodic(t, pulse_t, pulse, period, onset):
    """``sum_j pulse(t - onset - j T)`` of a pulse sampled at ``pulse_t`` (0 outside), one
    every ``period`` ``T`` (Eq 287 for a pulse of any shape), as averages over the cells of
    the uniform grid ``t``: the pulse's integral is kept whatever its duration against the
    grid spacing (a sealed spur space pressurizes within microseconds)."""
    t = np.asarray(t, dtype=float)
    dt = float(t[1] - t[0]) if t.size > 1 else float(period)
    pt = np.asarray(pulse_t, dtype=float)
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (pulse[1:] + pulse[:-1]) * np.diff(pt))])

    def F(x):                                  # integral of the pulse from its start to x
        return np.interp(x, pt, cum, left=0.0, right=cum[-1])

    s = np.mod(t - onset, period)
    out = np.zeros(np.shape(s))
    span = float(pt[-1]) + dt
    for j in range(-1, int(np.ceil(span / period)) + 1):
        x = s + j * period
        out = out + (F(x + 0.5 * dt) - F(x - 0.5 * dt)) / dt
    return out
