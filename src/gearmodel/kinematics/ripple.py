"""Flow-ripple metrics of a periodic flow signal (Chapter 4)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Ripple:
    """Mean, peak-to-peak ``delta``, non-uniformity ``delta/mean``, RMS of the ripple and the
    harmonic amplitudes per revolution (``harmonics[k]`` is the amplitude of the sine of
    ``k`` periods per revolution; ``harmonics[0]`` is the mean)."""

    mean: float
    peak_to_peak: float
    non_uniformity: float
    rms: float
    harmonics: np.ndarray

    @property
    def dominant(self):
        """Periods per revolution of the largest harmonic (k >= 1); 0 for a constant signal."""
        return dominant_harmonic(self.harmonics)

    @property
    def fundamental(self):
        """The ripple's period in periods per revolution: the greatest common divisor of the
        harmonics above :data:`SIGNIFICANT` of the largest one (2N for a dual-flank pump,
        N for a single-flank one); 0 for a constant signal."""
        return fundamental_order(self.harmonics)


#: harmonics below this fraction of the largest one do not count for :func:`fundamental_order`:
#: a simulated outlet flow (adaptive steps, 0.1 deg output samples) carries harmonics off the
#: multiples of 2N at up to 1e-3 of its largest one (Ref 2 spur VT, 200 bar)
SIGNIFICANT = 1e-2


def dominant_harmonic(harmonics):
    """Index ``k >= 1`` of the largest amplitude of ``harmonics``; 0 when every harmonic is
    round-off (below 1e-12 of the mean) or zero."""
    h = np.asarray(harmonics, dtype=float)
    if h.size < 2 or not np.max(h[1:]) > 1e-12 * abs(h[0]):
        return 0
    return int(np.argmax(h[1:]) + 1)


def fundamental_order(harmonics, significant=SIGNIFICANT):
    """Fundamental order of a periodic signal from its harmonic amplitudes.

    Parameters
    ----------
    harmonics : array_like
        Amplitudes per order, ``harmonics[0]`` the mean (as :attr:`Ripple.harmonics`).
    significant : float
        Orders whose amplitude is below this fraction of the largest one are ignored.

    Returns
    -------
    int
        The greatest common divisor of the significant orders: the number of times the signal
        repeats per revolution (0 for a constant signal).

    Notes
    -----
    A signal that repeats ``n`` times per revolution has harmonics only at multiples of ``n``;
    the largest harmonic alone can be a multiple of it (the pressurization spikes of a
    dual-flank pump make the 4N-th order larger than the 2N-th).
    """
    h = np.asarray(harmonics, dtype=float)
    dom = dominant_harmonic(h)
    if dom == 0:
        return 0
    orders = np.nonzero(h[1:] >= significant * h[dom])[0] + 1
    return int(np.gcd.reduce(orders))


def ripple(flow, periods_in_signal=1, per_revolution=1):
    """Metrics of ``flow`` sampled uniformly over whole periods (endpoint excluded).

    Parameters
    ----------
    flow : array_like
        Samples over ``periods_in_signal`` periods of the signal.
    periods_in_signal : int
        How many periods of the ripple the samples cover.
    per_revolution : int
        Ripple periods per shaft revolution: with samples over one pitch of an ``N``-tooth pump
        (one chamber cycle) pass ``N`` (single flank) so that harmonic indices are per
        revolution. Harmonic ``k`` of the signal becomes ``k * per_revolution /
        periods_in_signal`` per revolution.

    Notes
    -----
    One-sided amplitude spectrum ``2 |FFT| / n`` (the mean unhalved). The RMS is that of
    ``flow - mean``.
    """
    q = np.asarray(flow, dtype=float)
    n = q.size
    mean = float(q.mean())
    spec = np.abs(np.fft.rfft(q)) / n
    spec[1:] *= 2.0
    if n % 2 == 0:
        spec[-1] /= 2.0
    step = per_revolution / periods_in_signal
    if step != int(step):
        raise ValueError("per_revolution must be a multiple of periods_in_signal")
    step = int(step)
    harmonics = np.zeros(step * (len(spec) - 1) + 1)
    harmonics[::step] = spec
    delta = float(q.max() - q.min())
    return Ripple(mean=mean, peak_to_peak=delta, non_uniformity=delta / mean if mean else np.inf,
                  rms=float(np.sqrt(np.mean((q - mean) ** 2))), harmonics=harmonics)
