"""Fourier cosine series of periodic signals sampled over one period (Section 7.2)."""

from __future__ import annotations

import numpy as np

__all__ = ["cosine_series", "filtered", "resample_periodic", "synthesize"]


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
