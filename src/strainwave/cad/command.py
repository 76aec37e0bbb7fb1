"""``strainwave cad``: build, check and write the solids of a design.

:func:`run_cad` writes into ``out_dir`` (mm; every STEP product named after its part):

* ``circular_spline.step`` / ``.stl`` — the designed CS with its body: the spatial CS (all N
  section profiles lofted) or, for ``cup.compensation`` ``flexspline_shift`` / ``none``, the
  planar CS,
* ``circular_spline_ruled.step`` / ``.stl`` — two end sections joined by straight lines, and
  ``circular_spline_planar.step`` / ``.stl`` — the planar reference profile along the axis
  (spatial designs only: they are the alternatives to its spatial CS),
* ``flexspline.step`` / ``.stl`` — the FS rim deformed at the WG angle (the assembly part),
* ``flexspline_cup.step`` / ``.stl`` — the FS as it is made: the undeformed cup with
  diaphragm, hub and toothed rim (:mod:`strainwave.cad.cup`; not for ``teeth`` sectors),
* ``wave_generator.step`` / ``.stl`` — the wave generator at the same angle,
* ``assembly.step`` — CS, deformed FS and WG as named, coloured components,
* ``cad_checks.json`` — validity and volume against the independent estimate per part, and
  (unless ``check=False``) the interference and section-clearance checks
  (:mod:`strainwave.cad.run_checks`).

The parts and the checks are independent tasks run by ``jobs`` forked worker processes (default:
one per CPU), longest first; ``assembly.step`` is made from the three part files once they are
written (:func:`strainwave.cad.export.write_assembly_from_steps`), the interference screen
reads the two STL files.  Every file is first written to a hidden temporary directory inside
``out_dir`` and moved into place with :func:`os.replace` only after all parts were built and
checked, so a failure never leaves a half-written file.
"""

from __future__ import annotations

import json
import math
import multiprocessing
import os
import pathlib
import queue
import shutil
import signal
import tempfile
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from ..design import DesignResult
from ..enums import Compensation
from ..errors import InputError, StrainwaveError
from ..params import DesignParams
from . import CadError, export, occ
from .checks import check_solid
from .export import STL_TOLERANCE
from .solids import Part, build_circular_spline, build_flexspline, build_wave_generator

__all__ = ["run_cad", "STL_TOLERANCE", "PART_COLOURS", "part_plan"]

#: Assembly colours (RGB 0..1) so a CAD user tells the parts apart.
PART_COLOURS = {
    "circular_spline": (0.55, 0.57, 0.62),
    "flexspline": (0.85, 0.45, 0.10),
    "wave_generator": (0.20, 0.45, 0.80),
}
ASSEMBLY = ("circular_spline", "flexspline", "wave_generator")

Progress = Callable[[int, int, str], None]


def part_plan(result: DesignResult, teeth: int | None) -> list[tuple[str, str]]:
    """The parts ``(file name, label)`` a run writes, in order."""
    spatial = result.params.cup.compensation is Compensation.CIRCULAR_SPLINE
    plan = [("circular_spline", "spatial CS" if spatial else "planar CS")]
    if spatial:
        plan += [("circular_spline_ruled", "ruled CS"), ("circular_spline_planar", "planar CS")]
    plan.append(("flexspline", "deformed FS"))
    if teeth is None:
        plan.append(("flexspline_cup", "FS cup as made"))
    plan.append(("wave_generator", "wave generator"))
    return plan


def _build(
    name: str, result: DesignResult, teeth: int | None, phi_h: float, outer: float | None
) -> Part:
    if name.startswith("circular_spline"):
        spatial = result.params.cup.compensation is Compensation.CIRCULAR_SPLINE
        model = {
            "circular_spline": "spatial" if spatial else "planar",
            "circular_spline_ruled": "ruled",
            "circular_spline_planar": "planar",
        }[name]
        part = build_circular_spline(
            result, model, teeth=teeth, wg_angle=phi_h, outer_radius=outer, with_volume=True
        )
    elif name == "flexspline":
        part = build_flexspline(result, wg_angle=phi_h, teeth=teeth, with_volume=True)
    elif name == "flexspline_cup":
        from .cup import build_flexspline_cup

        part = build_flexspline_cup(result, with_volume=True)
    else:
        part = build_wave_generator(result, wg_angle=phi_h, with_volume=True)
    part.name = name
    return part


def _make_part(
    name: str,
    label: str,
    result: DesignResult,
    opts: dict[str, Any],
    tmp: pathlib.Path,
    say: Callable[[str], None],
) -> tuple[Part, dict[str, Any]]:
    """Build, check and write one part (STEP, STL); its entry of ``cad_checks.json``."""
    say(f"building {label}")
    try:
        part = _build(name, result, opts["teeth"], opts["phi_h"], opts["outer"])
    except StrainwaveError:
        raise
    except Exception as exc:  # noqa: BLE001 - OCC raises bare Standard_Failure subclasses
        raise CadError(f"building {label} failed: {type(exc).__name__}: {exc}") from None
    chk = check_solid(part)
    if not chk.ok:
        raise CadError(
            f"{label} failed its check: valid={chk.valid} closed={chk.closed} "
            f"solids={chk.solids} volume={chk.volume:.4f} mm^3 vs estimate "
            f"{chk.estimate:.4f} mm^3 ({chk.relative_error:+.2e})"
        )
    say(f"built and checked {label}")
    entry: dict[str, Any] = {
        "volume_mm3": chk.volume,
        "estimate_mm3": chk.estimate,
        "relative_error": chk.relative_error,
        "faces": chk.faces,
        "valid": chk.valid,
        "closed": chk.closed,
        "bbox_mm": occ.bbox(part.shape).tolist(),
    }
    if name == "circular_spline":
        entry["outer_radius_mm"] = part.meta["outer_radius"]
    if name == "flexspline_cup":
        c = part.meta["cup"]
        entry["cup_mm"] = {k: getattr(c, k) for k in c.__dataclass_fields__}
    export.write_step(part.shape, tmp / f"{name}.step", name)
    if name in ASSEMBLY:  # what the assembly (another task, maybe another process) needs
        faces, edges, vertices = export.shape_tolerances(part.shape)
        np.savez(_tolerance_file(tmp, name), faces=faces, edges=edges, vertices=vertices)
    if opts["stl"]:
        export.write_stl(part.shape, tmp / f"{name}.stl")
    say(f"wrote {name}.step" + (" and .stl" if opts["stl"] else ""))
    return part, entry


#: The independent tasks, longest first (measured on seed-L80: CS and FS ~4.5 s of CPU each, the
#: cup ~2.7 s, the ruled and planar CS ~2.2 s, the clearance check ~1.5 s, the WG ~0.3 s), so
#: that the workers that finish first take the short ones; the WG early: the assembly needs it.
TASK_ORDER = (
    "flexspline",
    "circular_spline",
    "wave_generator",
    "flexspline_cup",
    "circular_spline_ruled",
    "circular_spline_planar",
    "clearance",
)


def _tolerance_file(tmp: pathlib.Path, name: str) -> pathlib.Path:
    """The sub-shape tolerances of an assembly part (in the run's temporary directory only)."""
    return tmp / f".{name}.tolerances.npz"


def _assembly(tmp: pathlib.Path, say: Callable[[str], None]) -> None:
    """``assembly.step`` from the part files already written (no second STEP transfer)."""
    say("writing assembly.step")
    tolerances = {}
    for n in ASSEMBLY:
        with np.load(_tolerance_file(tmp, n)) as z:
            tolerances[n] = (z["faces"], z["edges"], z["vertices"])
    export.write_assembly_from_steps(
        {n: tmp / f"{n}.step" for n in ASSEMBLY}, tmp / "assembly.step", tolerances, PART_COLOURS
    )


def _interference(
    result: DesignResult, opts: dict[str, Any], tmp: pathlib.Path, say: Callable[[str], None]
) -> dict[str, Any]:
    """The interference screen on the STL meshes written (and, above its resolution, the exact
    common of the sector solids): the ``checks.interference`` entry of cad_checks.json."""
    from .run_checks import (
        CLEARANCE_TEETH,
        INTERFERENCE_RESOLUTION,
        sector_common,
        stl_interference,
    )

    say("interference check")
    t0 = time.perf_counter()
    vols = stl_interference(
        tmp / "flexspline.stl", {"circular_spline": tmp / "circular_spline.stl"}
    )
    out: dict[str, Any] = {
        "method": "STL meshes (manifold3d), full parts",
        "deflection_mm": STL_TOLERANCE,
        "resolution_mm3": INTERFERENCE_RESOLUTION,
        "volume_mm3": vols,
    }
    if vols["circular_spline"] >= INTERFERENCE_RESOLUTION:  # contact or interference?
        out["sector_teeth"] = CLEARANCE_TEETH
        out["sector_common_mm3"] = sector_common(result, opts["phi_h"], opts["outer"])
    out["seconds"] = time.perf_counter() - t0
    return out


def _clearance(
    result: DesignResult, opts: dict[str, Any], say: Callable[[str], None]
) -> dict[str, Any]:
    from .run_checks import clearance_check

    say("section clearance check")
    out = clearance_check(result, opts["phi_h"], opts["outer"])
    say("section clearance checked")
    return out


def _run_task(
    task: str,
    labels: dict[str, str],
    result: DesignResult,
    opts: dict[str, Any],
    tmp: pathlib.Path,
    say: Callable[[str], None],
) -> Any:
    """One task: a part (its cad_checks.json entry), ``clearance``, ``assembly`` or
    ``interference``."""
    if task == "clearance":
        return _clearance(result, opts, say)
    if task == "assembly":
        return _assembly(tmp, say)
    if task == "interference":
        return _interference(result, opts, tmp, say)
    return _make_part(task, labels[task], result, opts, tmp, say)[1]


def _worker(tasks: Any, results: Any, args: tuple) -> None:  # pragma: no cover - in the child
    """A worker process: run the tasks from ``tasks`` until None, report on ``results``.

    A terminal's Ctrl-C goes to the parent, which ends the workers (SIGTERM, by default a quiet
    exit here: not the run's :class:`~strainwave.io.signals.Interrupted` inherited by the fork)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)

    def say(what: str) -> None:
        results.put(("msg", what))

    labels, result, opts, tmp = args
    while (task := tasks.get()) is not None:
        try:
            results.put(("done", task, _run_task(task, labels, result, opts, tmp, say)))
        except StrainwaveError as exc:
            results.put(("error", task, str(exc)))
            return
        except Exception as exc:  # noqa: BLE001 - any failure is reported as one line
            results.put(("error", task, f"{type(exc).__name__}: {exc}"))
            return


def _default_jobs() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


def run_cad(
    params: DesignParams,
    result: DesignResult,
    out_dir: pathlib.Path,
    *,
    teeth: int | None = None,
    wg_angle_deg: float = 0.0,
    progress: Progress | None = None,
    outer_radius: float | None = None,
    stl: bool = True,
    check: bool = True,
    jobs: int | None = None,
) -> list[pathlib.Path]:
    """Build, check and write the solids of ``result`` into ``out_dir``.

    Parameters
    ----------
    params : DesignParams
        The design input (for the names in the check file).
    result : DesignResult
        :func:`strainwave.design.design` of ``params``.
    out_dir : pathlib.Path
        Output directory (created if missing).
    teeth : int or None
        None (all teeth) or K teeth/spaces around the meshing zone (quick looks; no cup).
    wg_angle_deg : float
        WG angle in degrees (the only degree input; converted here).
    progress : callable, optional
        ``progress(done, total, label)`` callback.
    outer_radius : float, optional
        CS body outer radius (mm); default :func:`strainwave.cad.solids.default_outer_radius`.
    stl : bool
        Also write the STL files (the interference check reads them; without STL it is
        skipped).
    check : bool
        Run the interference and section-clearance checks (:mod:`strainwave.cad.run_checks`)
        and record them in ``cad_checks.json``.
    jobs : int, optional
        1: everything in this process; N >= 2 (default: the CPUs this process may use): the
        parts and checks as tasks of up to N forked worker processes (longest first, the
        assembly and the interference screen as soon as the files they read are written).

    Returns
    -------
    list of pathlib.Path
        The written files, in order.

    Raises
    ------
    InputError
        ``teeth`` outside ``[1, z1 - 1]`` or a non-finite ``wg_angle_deg`` (named by those
        parameter names; the CLI words them as its options).
    CadError
        With one line naming the part that failed; nothing is left in ``out_dir`` then.
    """
    if not math.isfinite(wg_angle_deg):
        raise InputError("wg_angle_deg", f"must be finite, got {wg_angle_deg!r}")
    if teeth is not None and not 1 <= teeth < result.geometry.z1:
        raise InputError(
            "teeth",
            f"got {teeth!r}; must be a whole number of teeth from 1 to {result.geometry.z1 - 1}",
        )
    if jobs is None:
        jobs = _default_jobs()
    phi_h = math.radians(wg_angle_deg)
    opts = {
        "teeth": teeth,
        "phi_h": phi_h,
        "outer": outer_radius,
        "stl": stl,
        "check": check,
    }
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    plan = part_plan(result, teeth)
    labels = dict(plan)
    # the tasks and what each waits for (the assembly reads three STEP files, the interference
    # screen two STL files)
    after: dict[str, set[str]] = {n: set() for n in TASK_ORDER if n in labels}
    if check:
        after["clearance"] = set()
    after["assembly"] = set(ASSEMBLY)
    if check and stl:
        after["interference"] = {"circular_spline", "flexspline"}
    # steps: building + built + wrote per part, the clearance (2), assembly, interference, done
    total = 3 * len(plan) + (2 if check else 0) + 1 + (1 if check and stl else 0) + 1
    done = 0

    def say(what: str) -> None:
        nonlocal done
        done += 1
        if progress:
            progress(min(done, total - 1), total, what)

    tmp = pathlib.Path(tempfile.mkdtemp(prefix=".strainwave-cad-", dir=out_dir))
    umask = os.umask(0)
    os.umask(umask)
    workers: list[Any] = []
    try:
        report: dict[str, Any] = {
            "design": params.name,
            "compensation": result.params.cup.compensation.value,
            "wg_angle_deg": wg_angle_deg,
            "teeth": teeth,
            "stl_tolerance_mm": STL_TOLERANCE,
            "parts": {},
        }
        args = (labels, result, opts, tmp)
        outcome: dict[str, Any] = {}
        if jobs <= 1:
            order = [*[t for t in after if not after[t]], *[t for t in after if after[t]]]
            for task in order:
                outcome[task] = _run_task(task, labels, result, opts, tmp, say)
        else:
            outcome = _run_parallel(after, args, min(jobs, len(after)), say, workers)
        for name, _ in plan:
            report["parts"][name] = outcome[name]
        checks: dict[str, Any] = {}
        if "interference" in outcome:
            checks["interference"] = outcome["interference"]
        if "clearance" in outcome:
            checks["section_clearance"] = outcome["clearance"]
        if checks:
            report["checks"] = checks
        (tmp / "cad_checks.json").write_text(json.dumps(report, indent=2), encoding="utf-8")
        written: list[pathlib.Path] = []
        for name, _ in plan:
            written.append(out_dir / f"{name}.step")
            if stl:
                written.append(out_dir / f"{name}.stl")
        written += [out_dir / "assembly.step", out_dir / "cad_checks.json"]
        for path in written:
            os.chmod(tmp / path.name, 0o666 & ~umask)
            os.replace(tmp / path.name, path)
        if progress:
            progress(total, total, "done")
        return written
    except OSError as exc:
        raise CadError(f"writing CAD files to {out_dir} failed: {exc}") from None
    finally:
        for w in workers:
            if w.is_alive():
                w.terminate()
            w.join()
        shutil.rmtree(tmp, ignore_errors=True)


def _run_parallel(
    after: dict[str, set[str]],
    args: tuple,
    count: int,
    say: Callable[[str], None],
    workers: list[Any],
) -> dict[str, Any]:
    """Run the tasks ``after`` (task -> the tasks it waits for) on ``count`` forked workers
    (appended to ``workers``; the caller ends them); their results by task.  This process only
    hands out the tasks (the ready ones in their order, the others as their inputs are done)
    and relays the workers' progress."""
    ctx = multiprocessing.get_context("fork")
    tasks: Any = ctx.Queue()
    results: Any = ctx.Queue()
    for _ in range(count):  # forked before this process starts a queue's feeder thread
        w = ctx.Process(target=_worker, args=(tasks, results, args), daemon=True)
        w.start()
        workers.append(w)
    waiting = {t: set(d) for t, d in after.items() if d}
    for t, d in after.items():
        if not d:
            tasks.put(t)
    out: dict[str, Any] = {}
    while len(out) < len(after):
        try:
            msg = results.get(timeout=1.0)
        except queue.Empty:
            if not all(w.is_alive() for w in workers):
                raise CadError("a CAD worker process died") from None
            continue
        if msg[0] == "msg":
            say(msg[1])
        elif msg[0] == "error":
            raise CadError(msg[2])
        else:
            out[msg[1]] = msg[2]
            for t in list(waiting):
                waiting[t].discard(msg[1])
                if not waiting[t]:
                    del waiting[t]
                    tasks.put(t)
    for _ in workers:
        tasks.put(None)
    for w in workers:  # all results are in: the workers are only leaving
        w.join(timeout=10.0)
    return out
