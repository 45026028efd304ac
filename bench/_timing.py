"""Timing helpers shared by every benchmark module: medians of repeated calls, in one process."""

from __future__ import annotations

import statistics
import time
from dataclasses import dataclass


def median_time(f, *, min_time: float = 0.2, repeats: int = 7, max_calls: int = 100_000) -> float:
    """Median seconds per call of f(), over `repeats` rounds each lasting about min_time / repeats."""
    f()  # warm up (imports, caches)
    t0 = time.perf_counter()
    f()
    one = max(time.perf_counter() - t0, 1e-7)
    per_round = max(1, min(max_calls, int(min_time / repeats / one)))
    samples = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(per_round):
            f()
        samples.append((time.perf_counter() - t0) / per_round)
    return statistics.median(samples)


@dataclass
class Row:
    """One line of the benchmark table: robodyn's time next to a named baseline measured in the same process.

    `target` is the speed-up asked for (baseline / ours >= target), or None when the row is informational;
    `limit_s` is an absolute limit in seconds for rows without a baseline (None otherwise).
    """

    case: str
    ours_s: float
    baseline: str = ""
    baseline_s: float | None = None
    target: float | None = None
    limit_s: float | None = None

    @property
    def ratio(self) -> float | None:
        return None if self.baseline_s is None else self.baseline_s / self.ours_s

    @property
    def ok(self) -> bool | None:
        if self.target is not None and self.ratio is not None:
            return self.ratio >= self.target
        if self.limit_s is not None:
            return self.ours_s <= self.limit_s
        return None


def fmt_time(s: float | None) -> str:
    if s is None:
        return "-"
    if s < 1e-3:
        return f"{s * 1e6:.1f} us"
    if s < 1:
        return f"{s * 1e3:.2f} ms"
    return f"{s:.2f} s"
