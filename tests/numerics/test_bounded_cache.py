"""BoundedCache: the bound holds, the least recently used entry goes first, values are right."""

from __future__ import annotations

import pickle

import pytest

from rollerracer.errors import InvalidParameterError
from rollerracer.numerics import BoundedCache


def test_filled_past_its_bound_it_keeps_the_most_recent_entries():
    cache: BoundedCache[int, int] = BoundedCache(4)
    calls = []

    def square(k):
        calls.append(k)
        return k * k

    for k in range(10):
        assert cache.get(k, lambda k=k: square(k)) == k * k
    assert len(cache) == 4
    assert [k for k in range(10) if k in cache] == [6, 7, 8, 9]
    assert cache.get(9, lambda: -1) == 81  # kept: not recomputed
    assert cache.get(0, lambda: square(0)) == 0  # evicted: recomputed
    assert calls == list(range(10)) + [0]


def test_a_hit_makes_an_entry_recent():
    cache: BoundedCache[str, int] = BoundedCache(2)
    cache.get("a", lambda: 1)
    cache.get("b", lambda: 2)
    cache.get("a", lambda: -1)  # a is now the most recent
    cache.get("c", lambda: 3)  # evicts b
    assert "a" in cache and "b" not in cache and "c" in cache


@pytest.mark.parametrize("bad", [0, -3, 2.5, True, "4"])
def test_the_bound_must_be_a_positive_integer(bad):
    with pytest.raises(InvalidParameterError, match="maxsize must be a positive integer"):
        BoundedCache(bad)


def test_a_pickled_cache_keeps_its_bound_and_drops_its_entries():
    cache: BoundedCache[int, int] = BoundedCache(3)
    cache.get(1, lambda: 1)
    copy = pickle.loads(pickle.dumps(cache))
    assert copy.maxsize == 3 and len(copy) == 0
    assert copy.get(1, lambda: 5) == 5
