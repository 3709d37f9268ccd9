"""numba, imported on first use: ``import skisim`` and the statics never load it."""

from __future__ import annotations

_COMPILED: dict = {}


def njit_cached(fn):
    """``numba.njit(cache=True)(fn)``, once per process (the dispatcher is reused)."""
    compiled = _COMPILED.get(fn)
    if compiled is None:
        import numba

        compiled = _COMPILED[fn] = numba.njit(cache=True)(fn)
    return compiled
