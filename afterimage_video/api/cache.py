"""Renders kept for reuse: what the studio keeps loaded between two changes of a setting.

The same :class:`RenderSettings` give the same images (the pipeline is pure and seeded),
and the same images at the same timing and viewing the same percepts, so a change of the
timing re-renders no image, and undoing a change renders nothing at all. The shapes keep
their fonts loaded themselves (shapes.text caches them by file; the studio's uploads are
named by their content, so a name always stands for the same bytes).
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Callable, Hashable
from typing import Generic, TypeVar

_V = TypeVar("_V")


class Kept(Generic[_V]):
    """The last values by key, computed on a miss, as many as weigh `size` in all (each
    value weighs what get() is told, 1 unless told; the newest is kept whatever it weighs);
    safe to share between threads."""

    def __init__(self, size: int) -> None:
        self.size = size
        self._values: OrderedDict[Hashable, tuple[_V, int]] = OrderedDict()
        self._lock = threading.Lock()

    def get(self, key: Hashable, compute: Callable[[], _V], weight: int = 1) -> _V:
        with self._lock:
            if key in self._values:
                self._values.move_to_end(key)
                return self._values[key][0]
        value = compute()  # outside the lock: another thread may render meanwhile
        with self._lock:
            self._values[key] = (value, weight)
            while len(self._values) > 1 and self.weight() > self.size:
                self._values.popitem(last=False)
        return value

    def weight(self) -> int:
        return sum(weight for _, weight in self._values.values())

    def __len__(self) -> int:
        return len(self._values)


# What one kept render or percept weighs: a unit for each 2 million pixels begun. A 4K
# sequence's percepts hold some 300 MB of arrays; keeping six of them (1.8 GB) made every
# update of the studio at 4K a half slower again, fresh memory being slow to come by.
PIXELS_A_UNIT = 2_000_000


def weight_of(width: int, height: int) -> int:
    """How much a render or its percepts of this size weigh in a RenderCache."""
    return -(-width * height // PIXELS_A_UNIT)


class RenderCache:
    """Renders and percepts by what decides them; pass one to several Sequences to share."""

    def __init__(self, renders: int = 6) -> None:
        self.rendered: Kept[object] = Kept(renders)
        self.percepts: Kept[object] = Kept(renders)
        self.images: Kept[object] = Kept(renders * 8)
