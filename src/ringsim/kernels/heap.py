"""Min-heaps of per-particle next-event times: an indexed binary heap and the event queue.

``heap[k]`` is a particle id, ``where[i]`` the heap slot of particle i, and the key
of particle i is ``key[i]``.  Every particle has exactly one slot (its earliest
predicted event, ``inf`` if none), so updates are O(log N) sift operations.
"""

from __future__ import annotations

from numba import njit

from ringsim.kernels.jit import no_refcount


@no_refcount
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


@no_refcount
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


@no_refcount
def heap_build(heap, where, key):
    """Arrange all particle ids into a valid heap ordered by ``key``."""
    n = heap.shape[0]
    for i in range(n):
        heap[i] = i
        where[i] = i
    for k in range((n >> 1) - 1, -1, -1):
        _sift_down(heap, where, key, k)


@no_refcount
def heap_update(heap, where, key, i):
    """Restore the heap after ``key[i]`` changed."""
    k = where[i]
    _sift_up(heap, where, key, k)
    _sift_down(heap, where, key, where[i])


# ---- the event queue of the frame loop ------------------------------------------------
# A 4-ary heap whose slots hold the key itself (qtime[k]) beside the particle id
# (qid[k]): a sift compares keys stored next to each other instead of chasing
# key[heap[k]] through memory, is half as deep as a binary heap, and picks the
# earliest of four children with selects rather than branches.  Events are ordered
# by (time, particle id), a strict total order: the sequence of events popped does
# not depend on how the heap is arranged.


@njit(cache=True, inline="always")
def _earlier(t1, i1, t2, i2):
    """(t1, i1) before (t2, i2); bitwise on the comparisons: no branch."""
    return (t1 < t2) | ((t1 == t2) & (i1 < i2))


@njit(cache=True, inline="always")
def _earliest_child(qtime, qid, first, n):
    """Slot of the earliest of the children first .. first + 3 (those < n)."""
    if first + 3 < n:
        k1 = (
            first + 1
            if _earlier(qtime[first + 1], qid[first + 1], qtime[first], qid[first])
            else first
        )
        k2 = (
            first + 3
            if _earlier(qtime[first + 3], qid[first + 3], qtime[first + 2], qid[first + 2])
            else first + 2
        )
        return k2 if _earlier(qtime[k2], qid[k2], qtime[k1], qid[k1]) else k1
    best = first
    for c in range(first + 1, n):
        if _earlier(qtime[c], qid[c], qtime[best], qid[best]):
            best = c
    return best


@no_refcount
def _queue_sift_up(qtime, qid, where, k, t, i):
    while k > 0:
        parent = (k - 1) >> 2
        if not _earlier(t, i, qtime[parent], qid[parent]):
            break
        qtime[k] = qtime[parent]
        qid[k] = qid[parent]
        where[qid[k]] = k
        k = parent
    qtime[k] = t
    qid[k] = i
    where[i] = k


@no_refcount
def _queue_sift_down(qtime, qid, where, k, t, i):
    n = qtime.shape[0]
    while True:
        first = 4 * k + 1
        if first >= n:
            break
        best = _earliest_child(qtime, qid, first, n)
        if not _earlier(qtime[best], qid[best], t, i):
            break
        qtime[k] = qtime[best]
        qid[k] = qid[best]
        where[qid[k]] = k
        k = best
    qtime[k] = t
    qid[k] = i
    where[i] = k


@no_refcount
def queue_build(qtime, qid, where, key):
    """Arrange all particles into the event queue ordered by (``key``, id)."""
    n = qtime.shape[0]
    for i in range(n):
        qtime[i] = key[i]
        qid[i] = i
        where[i] = i
    for k in range((n - 2) // 4, -1, -1):
        _queue_sift_down(qtime, qid, where, k, qtime[k], qid[k])


@no_refcount
def queue_update(qtime, qid, where, i, t):
    """Give particle i the new key t and restore the queue."""
    k = where[i]
    if t < qtime[k]:
        _queue_sift_up(qtime, qid, where, k, t, i)
    else:
        _queue_sift_down(qtime, qid, where, k, t, i)
