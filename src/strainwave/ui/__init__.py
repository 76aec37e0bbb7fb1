"""``strainwave ui``: a local web app on the library (the ``ui`` extra).

An adapter beside ``cad/``: a small ASGI app (Starlette on uvicorn) that serves one page and a
JSON API, and calls the library (``params_from_dict``, ``design``, ``params_to_dict``,
``design_checks``, ``write_bundle``, the CAD adapter), never the CLI.  Importing this package
imports nothing heavy; the web framework is imported by :mod:`strainwave.ui.app`.

Modules: :mod:`.form` (the form generated from the field spec, form values -> a design dict),
:mod:`.views` (a result -> the page's table, curves and checks), :mod:`.state` (the URL token),
:mod:`.jobs` (long jobs: the bundle, the solids in a worker process), :mod:`.app` (the routes),
:mod:`.server` (uvicorn on a socket), :mod:`.command` (the sub-command).
"""

__all__: list[str] = []
