"""Means, 95% intervals and paired comparisons of the episode rows (scipy.stats).

- A mean's interval is Student's t interval (``scipy.stats.t``) over the episodes.
- Two conditions run on the same seeds are compared episode by episode: the mean of
  the paired differences with its t interval, and a percent improvement (a ratio of
  means) with a paired BCa bootstrap interval (``scipy.stats.bootstrap``, resampling
  seeds, from a generator seeded explicitly so a report is reproducible).
- A censored episode's capture time is the tick limit (a lower bound of the true
  time): it stays in every mean, so a mean with censored episodes understates the
  true mean, and every table counts them.
- A comparison over fewer than ``MIN_PAIRS`` seeds gets no verdict in the report (its
  interval is still shown). A paired bootstrap over n seeds has C(2n - 1, n) distinct
  resamples: 3 for 2 seeds (a ``--quick`` run), 126 for 5, 92,378 for 10, the first
  count above the 9,999 resamples drawn; and Student's t factor, 12.7 at 2 seeds and
  2.78 at 5, is 2.26 at 10, within 15% of the normal 1.96, so the interval no longer
  rests mostly on a guessed spread.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy import stats

CONFIDENCE = 0.95
MIN_PAIRS = 10  # fewest seeds a comparison needs for a verdict (module docstring)
BOOTSTRAP_RESAMPLES = 9999
BOOTSTRAP_SEED = 20090601


@dataclass(frozen=True)
class Interval:
    """An estimate with its 95% interval over n episodes (nan bounds when n < 2)."""

    value: float
    low: float
    high: float
    n: int
    note: str = ""  # said beside the interval (a bootstrap that fell back to percentile)

    def excludes_zero(self) -> bool:
        return self.low > 0 or self.high < 0

    def contains(self, x: float) -> bool:
        return self.low <= x <= self.high

    def text(self, digits: int = 1, unit: str = "") -> str:
        if math.isnan(self.low):
            return f"{self.value:.{digits}f}{unit} (n = {self.n}, no interval)"
        note = f" ({self.note})" if self.note else ""
        return (f"{self.value:.{digits}f}{unit} [{self.low:.{digits}f}, "
                f"{self.high:.{digits}f}]{note}")


def mean_interval(values: Sequence[float], confidence: float = CONFIDENCE) -> Interval:
    """The mean and its t interval (a zero spread gives the mean as both bounds)."""
    data = np.asarray(values, dtype=float)
    n = len(data)
    if n == 0:
        raise ValueError("no episodes to average")
    mean = float(data.mean())
    if n < 2:
        return Interval(mean, math.nan, math.nan, n)
    sem = float(stats.sem(data))
    if sem == 0.0:
        return Interval(mean, mean, mean, n)
    low, high = stats.t.interval(confidence, n - 1, loc=mean, scale=sem)
    return Interval(mean, float(low), float(high), n)


def paired_difference(a: Sequence[float], b: Sequence[float]) -> Interval:
    """Mean of a - b over paired episodes (same seeds), with its t interval."""
    a, b = _paired(a, b)
    return mean_interval(a - b)


def percent_improvement(a: Sequence[float], b: Sequence[float], lower_is_better: bool,
                        seed: int = BOOTSTRAP_SEED) -> Interval:
    """How much better A is than B, in percent of B's mean, with a paired bootstrap
    interval: 100 (mean B - mean A) / mean B when lower is better (capture time),
    100 (mean A - mean B) / mean B when higher is better (reward, benefit)."""
    a, b = _paired(a, b)
    sign = -1.0 if lower_is_better else 1.0

    def statistic(x, y, axis=-1):
        mb = np.mean(y, axis=axis)
        return sign * 100.0 * (np.mean(x, axis=axis) - mb) / mb

    value = float(statistic(a, b))
    if len(a) < 2:
        return Interval(value, math.nan, math.nan, len(a))
    if np.all(a - b == a[0] - b[0]) and np.all(b == b[0]):
        return Interval(value, value, value, len(a))
    low, high = _bootstrap(statistic, a, b, "BCa", seed)
    if not (math.isnan(low) or math.isnan(high)):
        return Interval(value, low, high, len(a))
    # BCa is undefined on some degenerate samples (no spread in its jackknife): say so.
    low, high = _bootstrap(statistic, a, b, "percentile", seed)
    return Interval(value, low, high, len(a), "percentile bootstrap: BCa undefined here")


def _bootstrap(statistic, a, b, method: str, seed: int) -> tuple[float, float]:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        result = stats.bootstrap((a, b), statistic, paired=True, vectorized=True,
                                 confidence_level=CONFIDENCE, method=method,
                                 n_resamples=BOOTSTRAP_RESAMPLES,
                                 random_state=np.random.default_rng(seed))
    ci = result.confidence_interval
    return float(ci.low), float(ci.high)


def _paired(a: Sequence[float], b: Sequence[float]) -> tuple[np.ndarray, np.ndarray]:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.shape != b.shape or a.ndim != 1 or len(a) == 0:
        raise ValueError(f"paired samples need the same non-zero length, got {a.shape} "
                         f"and {b.shape}")
    return a, b
