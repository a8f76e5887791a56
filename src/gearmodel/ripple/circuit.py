"""Linearized circuit elements of the ripple-source model (Section 7.1, Eqs 271-279).

A pump's delivery and its load are a chain of capacitances (Eq 272, displacement chambers and
port volumes at constant bulk modulus) joined by resistances (Eq 274, orifices linearized about
their mean flow). :class:`Chain` is such a chain ending at a constant-pressure node; it gives
the frequency response of a flow injected at one node (the kinematic source S1, Eq 275-279)
and the free response from an initial pressure (the pressurization source S2, Eqs 280-285) as
sums of exponentials.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Chain", "capacitance", "orifice_resistance", "rc_impedance", "rc_response"]


def capacitance(volume, bulk_modulus):
    """Hydraulic capacitance of a volume [m^3/Pa] (Eq 272).

    Parameters
    ----------
    volume : array_like
        [m^3].
    bulk_modulus : array_like
        [Pa].

    Notes
    -----
    ``C = V / K`` linearizes Eq 271, ``p = p_0 + (1/C) int (Q - dV/dt) dt``, at constant ``K``.
    """
    return np.asarray(volume, dtype=float) / np.asarray(bulk_modulus, dtype=float)


def orifice_resistance(density, mean_flow, area, discharge_coefficient):
    """Resistance of an orifice linearized about its mean flow [Pa s/m^3] (Eq 274).

    Parameters
    ----------
    density : array_like
        [kg/m^3].
    mean_flow : array_like
        [m^3/s].
    area : array_like
        [m^2].
    discharge_coefficient : array_like
        ``c_q`` of Eq 273.

    Notes
    -----
    ``R = d(dp)/dQ = rho Q / (c_q^2 A^2)`` from ``Q = A c_q sqrt(2 dp / rho)`` (Eq 273). For an
    orifice sized to pass ``Q`` at ``dp`` this is ``2 dp / Q``, twice the secant ``dp / Q``.
    """
    rho, q, a, cq = (np.asarray(v, dtype=float) for v in (density, mean_flow, area,
                                                            discharge_coefficient))
    return rho * np.abs(q) / (cq * cq * a * a)


def rc_impedance(omega, capacitance, resistance):
    """Impedance of the kinematic source's load, a capacitance then a resistance (Eqs 278-279).

    Parameters
    ----------
    omega : array_like
        Angular frequency [rad/s].
    capacitance : array_like
        Pump capacitance ``C`` [m^3/Pa] (Eq 272).
    resistance : array_like
        Load resistance ``R`` [Pa s/m^3] (Eq 274).

    Returns
    -------
    ndarray of complex
        ``Z = Q_source / Q_out = 1 + i C R omega``: ``|Z| = sqrt(1 + C^2 R^2 omega^2)`` and
        ``arg Z = arctan(C R omega)`` (Eq 279).
    """
    return 1.0 + 1j * (np.asarray(capacitance, dtype=float) * np.asarray(resistance, dtype=float)
                       * np.asarray(omega, dtype=float))


def rc_response(t, omega, capacitance, resistance):
    """Periodic outlet flow of Eq 275 for the unit cosine source ``cos(omega t)`` (Eq 276).

    Returns
    -------
    ndarray
        ``Q_out = p / R = cos(omega t + phi) / sqrt(1 + C^2 R^2 omega^2)`` with
        ``phi = -arctan(C R omega)`` (Eq 277).
    """
    x = np.asarray(capacitance, dtype=float) * np.asarray(resistance, dtype=float) * omega
    return np.cos(omega * np.asarray(t, dtype=float) - np.arctan(x)) / np.sqrt(1.0 + x * x)


@dataclass(frozen=True)
class Chain:
    """A chain of ``n`` capacitances joined by ``n`` resistances, the last to a constant
    pressure (the reference).

    Node ``j`` (0-based) has capacitance ``capacitances[j]``; connection ``j`` joins node ``j``
    to node ``j + 1`` (the reference for the last one) through ``resistances[j]`` and carries
    ``q_j = (p_j - p_{j+1}) / R_j``. Pressures are relative to the reference. Then
    ``C_j dp_j/dt = q_{j-1} - q_j (+ a source injected at node j)``.

    Examples: the single-DC pressurization of Figure 194 is ``Chain((C1, C2), (R1, R2))``
    (Eq 280); the kinematic circuit of Figure 190 is ``Chain((C,), (R,))``.
    """

    capacitances: tuple
    resistances: tuple

    def __post_init__(self):
        c = np.asarray(self.capacitances, dtype=float).ravel()
        r = np.asarray(self.resistances, dtype=float).ravel()
        if c.size == 0 or c.size != r.size:
            raise ValueError(f"a chain needs as many resistances as capacitances, got {r.size} "
                             f"and {c.size}")
        if not (np.all(c > 0.0) and np.all(r > 0.0) and np.all(np.isfinite(c))
                and np.all(np.isfinite(r))):
            raise ValueError(f"chain capacitances and resistances must be finite and > 0, got "
                             f"C={c.tolist()}, R={r.tolist()}")
        object.__setattr__(self, "capacitances", tuple(c.tolist()))
        object.__setattr__(self, "resistances", tuple(r.tolist()))

    @property
    def size(self):
        return len(self.capacitances)

    def matrix(self):
        """``A`` of ``dp/dt = A p`` [1/s] (tridiagonal)."""
        c = np.asarray(self.capacitances)
        g = 1.0 / np.asarray(self.resistances)
        n = self.size
        a = np.zeros((n, n))
        for j in range(n):
            a[j, j] -= g[j] / c[j]
            if j + 1 < n:
                a[j, j + 1] += g[j] / c[j]
                a[j + 1, j] += g[j] / c[j + 1]
                a[j + 1, j + 1] -= g[j] / c[j + 1]
        return a

    def flow_row(self, connection):
        """Row ``w`` with ``q_connection = w @ p``."""
        w = np.zeros(self.size)
        w[connection] = 1.0 / self.resistances[connection]
        if connection + 1 < self.size:
            w[connection + 1] = -1.0 / self.resistances[connection]
        return w

    def modes(self, initial, connection):
        """Free response ``q_connection(t) = sum_m amplitude_m exp(rate_m t)`` from the
        pressures ``initial`` [Pa] at ``t = 0``.

        Returns
        -------
        rates : ndarray (n,)
            Eigenvalues of :meth:`matrix` [1/s], all real and negative (a chain of
            capacitances and resistances is a symmetrizable, dissipative system), slowest
            first.
        amplitudes : ndarray (n,)
            [m^3/s].
        """
        lam, vec = np.linalg.eig(self.matrix())
        lam, vec = lam.real, vec.real
        order = np.argsort(-lam)                  # slowest (closest to 0) first
        lam, vec = lam[order], vec[:, order]
        coef = np.linalg.solve(vec, np.asarray(initial, dtype=float))
        return lam, (self.flow_row(connection) @ vec) * coef

    def transfer(self, omega, node, connection):
        """Flow through ``connection`` per unit flow injected at ``node`` at ``omega`` [rad/s]
        (complex, one value per ``omega``); ``1 / transfer`` is the impedance of Eq 278."""
        om = np.atleast_1d(np.asarray(omega, dtype=float))
        a = self.matrix()
        c = np.asarray(self.capacitances)
        b = np.zeros(self.size)
        b[node] = 1.0 / c[node]
        eye = np.eye(self.size)
        out = np.empty(om.shape, dtype=complex)
        w = self.flow_row(connection)
        for i, wk in enumerate(om.ravel()):
            out.ravel()[i] = w @ np.linalg.solve(1j * wk * eye - a, b)
        return out.reshape(np.shape(omega)) if np.ndim(omega) else out[0]
