"""A bounded memo table: computed tables kept by key, the least recently used dropped first.

For the tables of quadrature nodes and re-expanded series that the period map and the
engines compute once per key (a panel count, a tolerance) and reuse: the bound is explicit,
so a long run over many distinct keys keeps at most ``maxsize`` of them.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Callable, Hashable
from typing import Generic, TypeVar

from ..errors import InvalidParameterError

__all__ = ["BoundedCache"]

K = TypeVar("K", bound=Hashable)
V = TypeVar("V")


class BoundedCache(Generic[K, V]):
    """At most ``maxsize`` entries; :meth:`get` computes a missing one and evicts the least
    recently used beyond the bound. Safe to share between threads (a value may be computed
    twice by two threads at once; both results are equal)."""

    def __init__(self, maxsize: int) -> None:
        if isinstance(maxsize, bool) or not isinstance(maxsize, int) or maxsize < 1:
            raise InvalidParameterError(f"maxsize must be a positive integer, got {maxsize!r}")
        self.maxsize = int(maxsize)
        self._data: OrderedDict[K, V] = OrderedDict()
        self._lock = threading.Lock()

    def get(self, key: K, compute: Callable[[], V]) -> V:
        """The value at ``key``, computed by ``compute()`` if it is not kept."""
        with self._lock:
            if key in self._data:
                self._data.move_to_end(key)
                return self._data[key]
        value = compute()
        with self._lock:
            self._data[key] = value
            self._data.move_to_end(key)
            while len(self._data) > self.maxsize:
                self._data.popitem(last=False)
        return value

    def __getstate__(self) -> dict:
        """Pickled without its entries (and its lock): a copy recomputes what it needs."""
        return {"maxsize": self.maxsize}

    def __setstate__(self, state: dict) -> None:
        self.__init__(state["maxsize"])

    def __len__(self) -> int:
        return len(self._data)

    def __contains__(self, key: object) -> bool:
        return key in self._data

    def clear(self) -> None:
        """Drop every entry."""
        with self._lock:
            self._data.clear()
