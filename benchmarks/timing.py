"""How make bench times what it compares: on a shared, noisy machine, a figure that compares two things is taken
in pairs (A B A B ... in one process), reported as the median of the per-round ratios with their minimum and
maximum, and a share or an efficiency outside its possible range is not printed (it says the machine was too
noisy) instead of a negative share or an efficiency of 196%.

A figure is a float, or a :class:`Figure` (median, min, max over rounds; ``None`` as the median: out of range).
"""

from __future__ import annotations

import os
import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass


@dataclass(frozen=True)
class Figure:
    """A figure with its spread over rounds: the median (None when out of its possible range), min and max."""

    median: float | None
    low: float
    high: float
    rounds: int

    def text(self) -> str:
        if self.median is None:
            return f"n/a: out of range ({self.low:.3g} to {self.high:.3g} over {self.rounds} rounds; noisy machine)"
        return f"{self.median:10.3f}  [{self.low:.3f} .. {self.high:.3f}, {self.rounds} rounds]"

    def as_json(self) -> dict[str, float | int | None]:
        return {"median": self.median, "min": self.low, "max": self.high, "rounds": self.rounds}


def load_average() -> float:
    """The machine's 1-minute load average (0 where the system does not tell)."""
    try:
        return os.getloadavg()[0]
    except OSError:
        return 0.0


def figure(values: list[float], low: float = float("-inf"), high: float = float("inf")) -> Figure:
    """The median of ``values`` with their spread; the median is None when it lies outside [low, high]."""
    med = statistics.median(values)
    return Figure(med if low <= med <= high else None, min(values), max(values), len(values))


def paired(cases: dict[str, Callable[[], object]], rounds: int) -> dict[str, list[float]]:
    """Wall times [s] of each case, the cases run in turn in every round (A B A B ...), so that a change of the
    machine's load falls on all of them alike."""
    times: dict[str, list[float]] = {name: [] for name in cases}
    for _ in range(rounds):
        for name, func in cases.items():
            t0 = time.perf_counter()
            func()
            times[name].append(time.perf_counter() - t0)
    return times


def ratios(numerator: list[float], denominator: list[float]) -> list[float]:
    """The per-round ratios of two paired series."""
    return [a / b for a, b in zip(numerator, denominator, strict=True)]
