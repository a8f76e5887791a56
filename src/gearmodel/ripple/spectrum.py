"""Fourier cosine series of periodic signals sampled over one period (Section 7.2)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["PeriodicPart", "cosine_series", "filtered", "periodic_part", "resample_periodic",
           "synthesize"]


def cosine_series(signal, harmonics=None):
    """Mean, amplitudes and phases of a periodic signal sampled uniformly over one period.

    Parameters
    ----------
    signal : array_like (..., n)
        Samples at ``theta_j = 2 pi j / n`` (last axis).
    harmonics : int, optional
        Number of harmonics returned (default all up to ``n // 2``).

    Returns
    -------
    mean : ndarray (...)
    amplitude, phase : ndarray (..., K)
        ``signal(theta) = mean + sum_k amplitude_k cos(k theta + phase_k)``, ``k = 1..K``
        [rad]; ``amplitude >= 0``.
    """
    x = np.asarray(signal, dtype=float)
    n = x.shape[-1]
    spec = np.fft.rfft(x, axis=-1) / n
    k_max = n // 2 if harmonics is None else min(int(harmonics), n // 2)
    amp = 2.0 * np.abs(spec[..., 1:k_max + 1])
    if n % 2 == 0 and k_max == n // 2:
        amp[..., -1] *= 0.5                      # the Nyquist term is not doubled
    return spec[..., 0].real, amp, np.angle(spec[..., 1:k_max + 1])


def synthesize(mean, amplitude, phase, theta):
    """``mean + sum_k amplitude_k cos(k theta + phase_k)`` at the angles ``theta`` [rad]."""
    k = np.arange(1, np.shape(amplitude)[-1] + 1)
    th = np.asarray(theta, dtype=float)[..., None]
    return np.asarray(mean)[..., None] + np.sum(np.asarray(amplitude)[..., None, :]
                                                * np.cos(k * th + np.asarray(phase)[..., None, :]),
                                                axis=-1)


def filtered(signal, transfer):
    """The periodic signal with harmonic ``k`` multiplied by ``transfer[..., k - 1]``.

    Parameters
    ----------
    signal : array_like (..., n)
        Uniform samples over one period.
    transfer : array_like of complex (..., K)
        Gain of harmonics ``1..K`` (``K >= n // 2``; the mean passes unchanged), e.g. the
        reciprocal of a load impedance (Eq 278).
    """
    x = np.asarray(signal, dtype=float)
    n = x.shape[-1]
    spec = np.fft.rfft(x, axis=-1)
    h = np.asarray(transfer)
    m = spec.shape[-1] - 1
    if h.shape[-1] < m:
        raise ValueError(f"transfer needs {m} harmonics for {n} samples, got {h.shape[-1]}")
    spec = spec.copy() if spec.base is not None else spec
    spec[..., 1:] = spec[..., 1:] * h[..., :m]
    return np.fft.irfft(spec, n, axis=-1)


def resample_periodic(x, values, n):
    """A periodic series sampled at ``x`` in ``[0, 2 pi)`` (increasing after wrapping) on ``n``
    uniform angles ``2 pi j / n`` by periodic linear interpolation."""
    x = np.mod(np.asarray(x, dtype=float), 2.0 * np.pi)
    order = np.argsort(x, kind="stable")
    xs, vs = x[order], np.asarray(values, dtype=float)[order]
    grid = 2.0 * np.pi * np.arange(n) / n
    return np.interp(grid, xs, vs, period=2.0 * np.pi)


@dataclass(frozen=True)
class PeriodicPart:
    """A signal over one revolution split by :func:`periodic_part`.

    Attributes
    ----------
    period : ndarray (n // periods,)
        The part that repeats every ``1/periods`` revolution, over one such period.
    drift : float
        The linear change over the revolution that was removed (end minus start of the fitted
        line, in the signal's unit).
    residual_rms : float
        RMS of what is neither: ``signal - drift line - period repeated`` (sub-harmonics,
        slow modes that are not linear over the revolution, noise).
    """

    period: np.ndarray
    drift: float
    residual_rms: float

    @property
    def peak_to_peak(self):
        """Peak-to-peak of the periodic part."""
        return float(np.ptp(self.period))


def periodic_part(signal, periods):
    """The part of a signal over one revolution that repeats ``periods`` times in it.

    Parameters
    ----------
    signal : array_like (n,)
        Samples at ``theta_j = 2 pi j / n`` over one revolution (endpoint excluded).
    periods : int
        Periods per revolution of the source (``N`` for the tooth pitch of an ``N``-tooth
        pump).

    Returns
    -------
    PeriodicPart

    Notes
    -----
    The signal is taken as ``x = c + D theta / (2 pi) + P(theta) + r`` with ``P`` of period
    ``2 pi / periods`` and zero mean. The means of the ``periods`` consecutive periods then
    rise linearly, by ``D / periods`` from one to the next, whatever ``P`` is: ``D`` is their
    least-squares slope (exact for a linear drift). With the drift line removed, the
    average of the periods sample by sample is ``c + P``, i.e. the harmonics at multiples of
    ``periods`` of the detrended signal (the others average out). A sample count that is not
    a multiple of ``periods`` is interpolated (periodically, linearly) onto the next multiple.
    """
    x = np.asarray(signal, dtype=float)
    m = int(periods)
    if m < 1:
        raise ValueError(f"periods = {periods}: allowed an integer >= 1")
    n = x.size
    if n % m:
        x = resample_periodic(2.0 * np.pi * np.arange(n) / n, x, m * (n // m + 1))
        n = x.size
    blocks = x.reshape(m, n // m)
    drift = 0.0
    if m > 1:
        drift = float(np.polyfit(np.arange(m), blocks.mean(axis=1), 1)[0] * m)
    line = drift * np.arange(n) / n
    period = (x - line).reshape(m, n // m).mean(axis=0)
    residual = x - line - np.tile(period, m)
    return PeriodicPart(period=period, drift=drift,
                        residual_rms=float(np.sqrt(np.mean(residual ** 2))))
