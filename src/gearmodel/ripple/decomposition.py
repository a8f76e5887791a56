"""Decomposition of simulated flow ripple into its kinematic and pressurization parts
(Section 7.1, Figures 185-186) and the numerical impedance of Section 7.3.3 (Eqs 289-290)."""

from __future__ import annotations

import numpy as np

__all__ = ["fit_pressurization", "numerical_impedance", "superposition_error"]


def numerical_impedance(q_vt, q_rt, harmonics):
    """``Z_k = Q_VT,k / Q_RT,k`` of the listed harmonics (Eq 290).

    Parameters
    ----------
    q_vt, q_rt : array_like (n,)
        The same ripple component (e.g. S2) of a VT and an RT run, uniform over one period.
    harmonics : array_like of int
        Harmonic orders per period (``1`` = the period itself).

    Returns
    -------
    ndarray of complex
        ``|Z|`` is the ratio of the amplitudes, ``arg Z`` the phase lag the load adds
        (Eq 289: the flow without load over the flow under it).
    """
    k = np.asarray(harmonics, dtype=int)
    a = np.fft.rfft(np.asarray(q_vt, dtype=float))[k]
    b = np.fft.rfft(np.asarray(q_rt, dtype=float))[k]
    with np.errstate(divide="ignore", invalid="ignore"):
        return a / b


def superposition_error(model, simulated):
    """RMS of the difference between two ripples (means removed) as a fraction of the
    simulated ripple's RMS (Figure 196)."""
    m = np.asarray(model, dtype=float)
    s = np.asarray(simulated, dtype=float)
    d = (m - m.mean()) - (s - s.mean())
    scale = float(np.std(s))
    return float(np.sqrt(np.mean(d * d)) / scale) if scale > 0.0 else float("nan")


def fit_pressurization(t, target, model, r1_start, shift_bound):
    """Fit the effective resistance ``R1`` and an onset shift to a simulated S2.

    Parameters
    ----------
    t : array_like (n,)
        Sample times [s] over one revolution.
    target : array_like (n,)
        The simulated pressurization ripple (full minus kinematic) [m^3/s].
    model : callable
        ``(r1, shift) -> flow`` (n,) of the closed-form S2 with that resistance and its onsets
        moved by ``shift`` [s].
    r1_start : float
        Starting value (e.g. the opening's effective resistance).
    shift_bound : float
        ``|shift|`` limit [s] (a fraction of the pitch period).

    Returns
    -------
    r1, shift : float
        Least squares of the ripple (means removed) over ``log R1`` and the shift.
    """
    from scipy.optimize import least_squares

    y = np.asarray(target, dtype=float)
    y = y - y.mean()

    def res(x):
        q = model(float(np.exp(x[0])), float(x[1]))
        return (q - q.mean()) - y

    x0 = np.array([np.log(r1_start), 0.0])
    lo = np.array([np.log(r1_start) - 12.0, -shift_bound])
    hi = np.array([np.log(r1_start) + 12.0, shift_bound])
    best = None
    # the onset shift makes the problem multimodal: start from a few shifts
    for s0 in np.linspace(-0.8, 0.8, 5) * shift_bound:
        sol = least_squares(res, np.array([x0[0], s0]), bounds=(lo, hi),
                            x_scale=np.array([1.0, shift_bound]))
        if best is None or sol.cost < best.cost:
            best = sol
    return float(np.exp(best.x[0])), float(best.x[1])
