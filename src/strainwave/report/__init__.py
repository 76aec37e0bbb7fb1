"""The HTML report and the deliverables bundle of a design (uses the optional ``plot`` extra).

:func:`strainwave.report.bundle.write_bundle` writes everything; :mod:`.checks` derives the
coded pass / warning / error checks; :mod:`.html` renders ``report.html``.
"""

from __future__ import annotations

from .checks import Check, design_checks

__all__ = ["Check", "design_checks", "write_bundle"]


def write_bundle(*args, **kwargs):
    """See :func:`strainwave.report.bundle.write_bundle` (imported lazily)."""
    from .bundle import write_bundle as _write

    return _write(*args, **kwargs)
