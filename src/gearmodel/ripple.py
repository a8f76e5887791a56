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
    def fundamental(self):
        """Periods per revolution of the largest harmonic (k >= 1)."""
        return int(np.argmax(self.harmonics[1:]) + 1) if len(self.harmonics) > 1 else 0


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
