"""Design-space sweeps and optimisation on Dask (the optional ``sweep`` extra, issue 10).

An adapter beside :mod:`strainwave.cad`: it calls the library (``design``,
``params_from_dict``, ``result_to_dict``) and never the CLI.

* :mod:`.spec` reads a SPEC file (``base``, ``[set]``, ``[vary]``, ``[sample]``, ``[collect]``)
  and expands it into design dicts, checking every key against the field spec first;
* :mod:`.worker` is what a worker runs: a design dict in, a flat row dict out;
* :mod:`.execute` runs the rows serially, on an embedded ``LocalCluster`` or on an existing
  Dask scheduler;
* :mod:`.store` keeps the journal that makes a sweep resumable and writes the Parquet / CSV
  tables; :mod:`.run` sequences a sweep; :mod:`.report` draws its HTML report;
* :mod:`.optimize` runs pymoo (NSGA-II / GA) through the same executor;
* :mod:`.command` adds ``strainwave sweep`` and ``strainwave optimize`` to the CLI.

Nothing here is imported by ``import strainwave``.
"""

from __future__ import annotations

__all__: list[str] = []
