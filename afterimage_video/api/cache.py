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
    """The last `size` values by key, computed on a miss; safe to share between threads."""

    def __init__(self, size: int) -> None:
        self.size = size
        self._values: OrderedDict[Hashable, _V] = OrderedDict()
        self._lock = threading.Lock()

    def get(self, key: Hashable, compute: Callable[[], _V]) -> _V:
        with self._lock:
            if key in self._values:
                self._values.move_to_end(key)
                return self._values[key]
        value = compute()  # outside the lock: another thread may render meanwhile
        with self._lock:
            self._values[key] = value
            while len(self._values) > self.size:
                self._values.popitem(last=False)
        return value


class RenderCache:
    """Renders and percepts by what decides them; pass one to several Sequences to share."""

    def __init__(self, renders: int = 6) -> None:
        self.rendered: Kept[object] = Kept(renders)
        self.percepts: Kept[object] = Kept(renders)
        self.images: Kept[object] = Kept(renders * 8)
