"""Named, reusable work buffers for the residual kernels.

The flux kernels write every intermediate into a buffer from a
:class:`Workspace` (``xp.multiply(a, b, out=buf)``) instead of allocating
temporaries, and :class:`cfd.solver.system.FlowSystem` calls them on chunks of
about :data:`CHUNK_FACES` faces so that those buffers stay in the CPU cache.
A buffer is a contiguous view into one flat array per name that grows to the
largest size asked for, so chunks of different shapes share the storage.
"""
from __future__ import annotations

import math

import numpy as np

CHUNK_FACES = 8192  # faces per kernel call (4096-16384 measured equal within noise; unchunked 1.5x slower)


class Workspace:
    """Pool of contiguous float64 work arrays, fetched by name and shape.

    Two names never alias; the same name returns the same storage on every
    call, so a kernel must not ask for one name twice for different data.
    """

    def __init__(self, xp=np):
        self.xp = xp
        self._pool = {}
        self._views = {}
        self._buffers = {}

    def get(self, name, shape):
        """Contiguous array of ``shape`` (contents undefined) stored under ``name``."""
        v = self._views.get((name, shape))
        if v is not None:
            return v
        size = math.prod(shape)
        buf = self._pool.get(name)
        if buf is None or buf.size < size:
            buf = self.xp.empty(size)
            self._pool[name] = buf
            self._views = {k: x for k, x in self._views.items() if k[0] != name}
            self._buffers.clear()
        v = buf[:size].reshape(shape)
        self._views[(name, shape)] = v
        return v

    def buffers(self, prefix, shape):
        """The :class:`Buffers` of ``shape`` whose names start with ``prefix`` (one object per
        prefix and shape, kept until a buffer of this workspace grows).
        """
        key = (prefix, shape)
        acc = self._buffers.get(key)
        if acc is None:
            acc = self._buffers[key] = Buffers(self, prefix, tuple(shape))
        return acc

    @property
    def nbytes(self):
        """Total size of the pooled arrays [bytes]."""
        return sum(b.nbytes for b in self._pool.values())


def einsum_into(xp, spec, a, b, out):
    """``out[...] = einsum(spec, a, b)``, written in place where the array module can
    (numpy; CuPy's einsum has no ``out`` and returns a new array).
    """
    if xp is np:
        return np.einsum(spec, a, b, out=out)
    out[...] = xp.einsum(spec, a, b)
    return out


class Buffers:
    """Work buffers of one trailing shape: ``B(name, *lead)`` is ``ws.get(prefix + name, lead +
    shape)``, remembered by name, so that a kernel's repeated requests cost a dictionary
    look-up by a string instead of building and hashing the full ``(name, shape)`` key (3400
    requests per SST residual on the 101 376-cell benchmark grid).
    """

    __slots__ = ("ws", "prefix", "shape", "_views")

    def __init__(self, ws, prefix, shape):
        self.ws, self.prefix, self.shape = ws, prefix, shape
        self._views = {}

    def __call__(self, name, *lead):
        """Contiguous array of shape ``lead + shape`` (contents undefined) stored as ``prefix + name``."""
        key = (name, *lead) if lead else name
        v = self._views.get(key)
        if v is None:
            v = self._views[key] = self.ws.get(self.prefix + name, lead + self.shape)
        return v
