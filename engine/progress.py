"""Progress bar for long runs: simulated time, ETA and the live real-time factor.

The live wall/sim is counted from the end of the first step, because the first step
compiles the kernels (or loads them from Taichi's offline cache), seconds that would
hide the steady rate on all but the longest runs.

tqdm does the terminal work (rate smoothing, ETA, redraw throttling); ``quiet``
silences it for scripts and tests.  Updates are batched so the bar costs nothing
measurable in the step loop.
"""
from __future__ import annotations

import sys
import time

from tqdm import tqdm


class Progress:
    """Progress over simulated seconds; ``advance(dt)`` once per step."""

    def __init__(self, total_sim_s: float, quiet: bool = False, label: str = "run", every: int = 25,
                 clock=time.perf_counter):
        self.quiet = quiet
        self._clock = clock
        self.every = max(1, int(every))
        self._pending = 0.0
        self._count = 0
        self._sim = 0.0
        self._first = None          # (wall, sim) at the end of the first step
        self.bar = None
        self.total = round(total_sim_s, 6)
        self._shown = 0.0
        if not quiet:
            self.bar = tqdm(total=round(total_sim_s, 6), unit="sim-s", desc=label, file=sys.stderr,
                            bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.2f}/{total:.2f} sim-s "
                                       "[{elapsed}<{remaining}{postfix}]", dynamic_ncols=True)

    def advance(self, dt: float) -> None:
        self._sim += dt
        if self.bar is None:
            return
        if self._first is None:
            self._first = (self._clock(), self._sim)
        self._pending += dt
        self._count += 1
        if self._count % self.every == 0:
            self._flush()
            sim = self._sim - self._first[1]
            if sim > 0.0:
                wall = self._clock() - self._first[0]
                self.bar.set_postfix_str(f"wall/sim {wall / sim:.3g}", refresh=False)

    def _flush(self) -> None:
        step = min(self._pending, self.total - self._shown)   # float sums may overshoot the total
        if step > 0:
            self.bar.update(step)
            self._shown += step
        self._pending = 0.0

    def close(self) -> None:
        if self.bar is not None:
            self._flush()
            self.bar.close()
