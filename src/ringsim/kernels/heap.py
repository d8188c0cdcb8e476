"""Indexed binary min-heap of per-particle next-event times.

``heap[k]`` is a particle id, ``where[i]`` the heap slot of particle i, and the key
of particle i is ``key[i]``.  Every particle has exactly one slot (its earliest
predicted event, ``inf`` if none), so updates are O(log N) sift operations.
"""

from __future__ import annotations

from numba import njit


@njit(cache=True)
def _sift_up(heap, where, key, k):
    i = heap[k]
    t = key[i]
    while k > 0:
        parent = (k - 1) >> 1
        p = heap[parent]
        if key[p] <= t:
            break
        heap[k] = p
        where[p] = k
        k = parent
    heap[k] = i
    where[i] = k


@njit(cache=True)
def _sift_down(heap, where, key, k):
    n = heap.shape[0]
    i = heap[k]
    t = key[i]
    while True:
        child = 2 * k + 1
        if child >= n:
            break
        other = child + 1
        if other < n and key[heap[other]] < key[heap[child]]:
            child = other
        q = heap[child]
        if key[q] >= t:
            break
        heap[k] = q
        where[q] = k
        k = child
    heap[k] = i
    where[i] = k


@njit(cache=True)
def heap_build(heap, where, key):
    """Arrange all particle ids into a valid heap ordered by ``key``."""
    n = heap.shape[0]
    for i in range(n):
        heap[i] = i
        where[i] = i
    for k in range((n >> 1) - 1, -1, -1):
        _sift_down(heap, where, key, k)


@njit(cache=True)
def heap_update(heap, where, key, i):
    """Restore the heap after ``key[i]`` changed."""
    k = where[i]
    _sift_up(heap, where, key, k)
    _sift_down(heap, where, key, where[i])
