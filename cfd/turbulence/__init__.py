"""RANS turbulence models and the exact wall distance.

Models are chosen by name from :data:`MODELS` (:func:`make_model`):

- ``sa`` (TMR standard Spalart-Allmaras), ``sa_noft2``;
- ``wilcox`` (Wilcox 1988 k-omega, the thesis's Eq. 3.19-3.24), ``bsl`` (Menter's
  baseline k-omega, used by the thesis), ``sst``, ``sst_v``, ``kw_vc`` (the thesis's
  k-omega with the P_omega enhancer, Eq. 3.26-3.27); every k-omega model takes
  ``vortex_correction`` and ``production_limit`` options.

The models are solved loosely coupled with the mean flow
(:mod:`cfd.turbulence.implicit`); the wall distance is exact
(:func:`wall_distance`).
"""
from .base import BlockFields, ModelTerms, TurbulenceModel
from .komega import VARIANTS, KOmega
from .spalart_allmaras import SpalartAllmaras
from .wall_distance import WALL_TYPES, wall_distance, wall_triangles

MODELS = {
    "sa": lambda **kw: SpalartAllmaras(**kw),
    "sa_noft2": lambda **kw: SpalartAllmaras(ft2=False, **kw),
    **{name: (lambda name=name: (lambda **kw: KOmega(name, **kw)))() for name in VARIANTS},
}


def make_model(name, **options):
    """A turbulence model by name (:data:`MODELS`) with its options."""
    if name not in MODELS:
        raise ValueError(f"turbulence model {name!r} not in {sorted(MODELS)}")
    try:
        return MODELS[name](**options)
    except TypeError as e:
        raise ValueError(f"turbulence model {name!r}: bad options {sorted(options)} ({e})") from None


__all__ = ["BlockFields", "KOmega", "MODELS", "ModelTerms", "SpalartAllmaras", "TurbulenceModel", "WALL_TYPES",
           "make_model", "wall_distance", "wall_triangles"]
