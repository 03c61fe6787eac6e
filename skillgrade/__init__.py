"""skillgrade: a behaviour-tree skill framework for robots that shape amorphous materials.

Its first application is iterative, adaptive sand profile grading (Lachmayer et al., the paper in
``shared/paper.md``): a py_trees tree observes the material, assesses the result and configures
another iteration of a skill until the task objective is met or progress stalls.

All quantities inside the package are SI (m, N, s, rad, kg, Pa); task files may use human units,
converted once in :mod:`skillgrade.units`.
"""

__version__ = "0.1.0"

from skillgrade._numba_cache import ensure_fresh as _ensure_fresh_numba_cache

_ensure_fresh_numba_cache()  # a kernel module changed: recompile everything once (see the module)
