"""How often risk_node assesses: at most one frame per period, on a clock that may jitter.

A frame is due when its time is not before the current slot's start minus
the tolerance. Each assessment moves the slot on by a whole period from the
later of the slot and the frame: two assessments are at least
``period - tolerance`` apart, a stretch W holds at most
``(W + tolerance) / period + 1`` of them (so the long-run rate is at most one
per period), and a frame that is late starts the next slot from itself (no
credit is saved up). Time going back (a bag loop, a restarted source) starts
over.
"""

from __future__ import annotations

TOLERANCE = 0.25     # of a period: how early a frame may come and still be due


class RateSlots:
    """Admission of frames at most once per ``period_ns`` (in whatever clock the caller passes)."""

    def __init__(self, period_ns: int, tolerance: float = TOLERANCE) -> None:
        self.period_ns = int(period_ns)
        self._early_ns = int(tolerance * period_ns)
        self._next_ns: int | None = None
        self._last_ns: int | None = None

    def due(self, t_ns: int) -> bool:
        """Whether a frame at ``t_ns`` may be assessed now."""
        if self._next_ns is None or self._last_ns is None or t_ns < self._last_ns:
            return True
        return t_ns >= self._next_ns - self._early_ns

    def take(self, t_ns: int) -> None:
        """Record an assessment at ``t_ns``."""
        start = t_ns if self._next_ns is None or self._last_ns is None or t_ns < self._last_ns \
            else max(self._next_ns, t_ns)
        self._next_ns = start + self.period_ns
        self._last_ns = t_ns
