"""Start-up: keep numpy submodules that scipy only lists from being executed.

scipy (1.17) builds an array-API view of numpy at import time by copying the numpy namespace
(``scipy._lib.array_api_compat.numpy``: ``hasattr(numpy, name)`` for every name in
``dir(numpy)``).  numpy imports ``numpy.f2py`` and ``numpy.testing`` lazily, on first attribute
access, so that copy executes both (with ``unittest`` and friends): about 0.1 s of every
process that imports scipy, for modules a design never uses.

:func:`defer_unused_numpy_modules` registers those two as lazy modules
(:class:`importlib.util.LazyLoader`, the standard library's own mechanism): they are in
``sys.modules`` and on ``numpy`` as before, and run the moment anything reads an attribute of
them (``numpy.testing.assert_allclose`` works as always).  Nothing is done for a module that is
already imported or that cannot be found.
"""

from __future__ import annotations

import importlib.util
import sys

__all__ = ["DEFERRED", "defer_unused_numpy_modules"]

#: numpy submodules that scipy's namespace copy touches and a design never uses
DEFERRED = ("numpy.f2py", "numpy.testing")


def defer_unused_numpy_modules() -> list[str]:
    """Register :data:`DEFERRED` as lazy modules; the names registered."""
    done: list[str] = []
    for name in DEFERRED:
        if name in sys.modules:
            continue
        parent_name, _, child = name.rpartition(".")
        parent = sys.modules.get(parent_name)
        if parent is None:  # numpy not imported yet: import it (the core needs it anyway)
            parent = importlib.import_module(parent_name)
        try:
            spec = importlib.util.find_spec(name)
        except (ImportError, ValueError):
            continue
        if spec is None or spec.loader is None:
            continue
        loader = importlib.util.LazyLoader(spec.loader)
        spec.loader = loader
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module
        loader.exec_module(module)  # defers: the module runs on first attribute access
        setattr(parent, child, module)
        done.append(name)
    return done


defer_unused_numpy_modules()  # on import: ``strainwave/__init__.py`` imports this module first
