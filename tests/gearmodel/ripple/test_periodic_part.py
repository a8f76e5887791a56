"""``periodic_part`` (the pump's periodic part of a signal over one revolution) and
``eq270_volume`` (Eq 270 of the displacement) against closed forms.

Independent references: a tooth-pitch harmonic ``a cos(22 theta)`` sampled where it reaches
``+-a`` has a peak-to-peak of exactly ``2 a``; a linear drift ``D theta / 2 pi`` adds a known
raw peak-to-peak but nothing periodic; a harmonic that is not a multiple of ``N`` averages to
zero over the ``N`` pitches; Eq 270 to first order is ``V dp / K``.
"""

from __future__ import annotations

import numpy as np
import pytest

from gearmodel.ripple import eq270_volume, periodic_part

N = 11
THETA = 2.0 * np.pi * np.arange(4356) / 4356          # 4356 = 396 samples per pitch


def test_a_pitch_harmonic_plus_a_linear_drift_splits_exactly():
    a, drift, mean = 0.2, 0.3, 201.0
    x = mean + a * np.cos(22 * THETA) + drift * THETA / (2 * np.pi)
    part = periodic_part(x, N)
    assert part.peak_to_peak == pytest.approx(2 * a, rel=1e-12)
    assert part.drift == pytest.approx(drift, rel=1e-10)
    assert part.residual_rms == pytest.approx(0.0, abs=1e-12)
    assert part.period.shape == (4356 // N,)
    assert np.mean(part.period) == pytest.approx(mean, rel=1e-14)
    # the raw samples read the drift as ripple: the first trough (theta = pi / 22) against
    # the crest at the end of the revolution, 2 a + D (1 - 1/44) to the sampling
    assert np.ptp(x) == pytest.approx(2 * a + drift * (1 - 1 / 44), rel=1e-3)


def test_the_periodic_part_is_the_harmonics_at_multiples_of_n():
    """The fold of the detrended signal is its inverse FFT over the orders 0, N, 2N, ...
    only; a sub-harmonic (order 5) and a shaft-order part stay out of it, in the residual
    (less what of them the drift line takes)."""
    rng = np.random.default_rng(3)
    pump = sum(rng.uniform(0.01, 0.1) * np.cos(k * THETA + rng.uniform(0, 6.3))
               for k in (11, 22, 44, 66, 88))
    other = 0.05 * np.cos(5 * THETA + 0.4) + 0.02 * np.sin(THETA)
    x = 200.0 + pump + other
    part = periodic_part(x, N)
    detrended = x - part.drift * np.arange(x.size) / x.size
    spec = np.fft.rfft(detrended)
    keep = np.zeros_like(spec)
    keep[::N] = spec[::N]
    assert np.allclose(part.period, np.fft.irfft(keep, x.size)[: x.size // N], atol=1e-12)
    # what is left of the other parts in the period is the sawtooth of the drift line that
    # they lent (a span |D| / N about the mean)
    shape = part.period - np.mean(part.period) - pump[: x.size // N]
    assert np.max(np.abs(shape)) <= abs(part.drift) / N
    rms_other = np.sqrt(0.05 ** 2 / 2 + 0.02 ** 2 / 2)
    assert part.residual_rms == pytest.approx(rms_other, rel=0.15)


def test_a_sample_count_off_the_pitch_grid_is_interpolated():
    th = 2.0 * np.pi * np.arange(1000) / 1000
    x = np.cos(22 * th) + 0.1 * th / (2 * np.pi)
    part = periodic_part(x, N)
    assert part.peak_to_peak == pytest.approx(2.0, rel=2e-3)
    assert part.drift == pytest.approx(0.1, rel=2e-2)


def test_one_period_per_revolution_keeps_the_signal():
    x = np.cos(THETA) + 0.5
    part = periodic_part(x, 1)
    assert part.drift == 0.0 and part.peak_to_peak == pytest.approx(2.0, rel=1e-12)
    with pytest.raises(ValueError):
        periodic_part(x, 0)


def test_eq270_volume_is_the_compression_of_the_displacement():
    """``V (1 - rho_low / rho_high)``; for a constant bulk modulus ``rho = rho0 exp(p / K)``
    it is ``V (1 - exp(-dp / K))``, ``V dp / K`` to first order (Eq 270)."""
    V, K, dp = 22.2e-6, 1.5e9, 200e5
    rho_low, rho_high = 850.0, 850.0 * np.exp(dp / K)
    assert eq270_volume(V, rho_low, rho_high) == pytest.approx(V * (1 - np.exp(-dp / K)),
                                                               rel=1e-12)
    assert eq270_volume(V, rho_low, rho_high) == pytest.approx(V * dp / K, rel=dp / K)
    assert eq270_volume(V, 850.0, 850.0) == 0.0
