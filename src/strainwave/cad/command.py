"""``strainwave cad``: build, check and write the solids of a design.

:func:`run_cad` writes into ``out_dir`` (mm):

* ``circular_spline.step`` / ``.stl`` — spatial CS (all N section profiles lofted),
* ``circular_spline_ruled.step`` / ``.stl`` — two end sections joined by straight lines,
* ``circular_spline_planar.step`` / ``.stl`` — the planar reference profile along the axis,
* ``flexspline.step`` / ``.stl`` — the FS deformed at the WG angle,
* ``wave_generator.step`` / ``.stl`` — the wave generator at the same angle: the cam, or the
  four rollers / two discs as configured (several solids in one compound),
* ``assembly.step`` — spatial CS, FS and WG as named, coloured parts,
* ``cad_checks.json`` — validity, volume against the independent estimate, per part.

Every file is first written to a hidden temporary directory inside ``out_dir`` and moved into
place with :func:`os.replace` only after all parts were built and checked, so a failure never
leaves a half-written file behind.
"""

from __future__ import annotations

import json
import math
import os
import pathlib
import shutil
import tempfile
from collections.abc import Callable

from ..design import DesignResult
from ..errors import InputError, StrainwaveError
from ..params import DesignParams
from . import CadError, occ
from .checks import check_solid
from .solids import Part, build_circular_spline, build_flexspline, build_wave_generator

__all__ = ["run_cad", "STL_TOLERANCE", "PART_COLOURS"]

#: STL chordal deflection (mm): 5 um, far below a tooth's 0.5 mm module, 0.3 s per part.
STL_TOLERANCE = 0.005
#: Assembly colours (RGB 0..1) so a CAD user tells the parts apart.
PART_COLOURS = {
    "circular_spline": (0.55, 0.57, 0.62),
    "flexspline": (0.85, 0.45, 0.10),
    "wave_generator": (0.20, 0.45, 0.80),
}


def _write_stl(part: Part, path: pathlib.Path) -> None:
    from build123d import export_stl

    with occ.quiet_stdout():
        ok = export_stl(_b3d(part), str(path), tolerance=STL_TOLERANCE, angular_tolerance=0.2)
    if not ok:
        raise CadError(f"STL export failed for {path.name}")


def _b3d(part: Part, **kw):
    """The build123d wrapper of a part: a Solid, or a Compound for a multi-solid part."""
    from build123d import Compound, Solid

    return Compound(part.shape, **kw) if part.solid_count > 1 else Solid(part.shape, **kw)


def _write_assembly(parts: dict[str, Part], path: pathlib.Path) -> None:
    from build123d import Color, Compound, export_step

    children = [_b3d(p, label=name, color=Color(*PART_COLOURS[name])) for name, p in parts.items()]
    asm = Compound(children=children, label="strainwave_assembly")
    with occ.quiet_stdout():
        ok = export_step(asm, str(path))
    if not ok:
        raise CadError(f"STEP export failed for {path.name}")


def run_cad(
    params: DesignParams,
    result: DesignResult,
    out_dir: pathlib.Path,
    *,
    teeth: int | None = None,
    wg_angle_deg: float = 0.0,
    progress: Callable[[int, int, str], None] | None = None,
    outer_radius: float | None = None,
    stl: bool = True,
) -> list[pathlib.Path]:
    """Build, check and write the solids of ``result`` into ``out_dir``.

    Parameters
    ----------
    params : the design input (for the names in the check file).
    result : :func:`strainwave.design.design` of ``params``.
    out_dir : output directory (created if missing).
    teeth : None (all teeth) or K teeth/spaces around the meshing zone (quick looks).
    wg_angle_deg : WG angle in degrees (the only degree input; converted here).
    progress : ``progress(done, total, label)`` callback.
    outer_radius : CS blank outer radius (mm); default largest root radius + 3 m.
    stl : also write the STL files.

    Returns
    -------
    The written files, in order.

    Raises
    ------
    InputError
        ``teeth`` outside ``[1, z1 - 1]`` or a non-finite ``wg_angle_deg`` (named by those
        parameter names; the CLI words them as its options).
    CadError (a :class:`~strainwave.errors.StrainwaveError`)
        With one line naming the part that failed; nothing is left in ``out_dir`` then.
    """
    if not math.isfinite(wg_angle_deg):
        raise InputError("wg_angle_deg", f"must be finite, got {wg_angle_deg!r}")
    if teeth is not None and not 1 <= teeth < result.geometry.z1:
        raise InputError(
            "teeth",
            f"got {teeth!r}; must be a whole number of teeth from 1 to {result.geometry.z1 - 1}",
        )
    phi_h = math.radians(wg_angle_deg)
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    steps = [
        ("circular_spline", "spatial CS"),
        ("circular_spline_ruled", "ruled CS"),
        ("circular_spline_planar", "planar CS"),
        ("flexspline", "deformed FS"),
        ("wave_generator", "wave generator"),
    ]
    total = len(steps) * (3 if stl else 2) + 2
    done = 0

    def tick(label: str) -> None:
        nonlocal done
        done += 1
        if progress:
            progress(done, total, label)

    tmp = pathlib.Path(tempfile.mkdtemp(prefix=".strainwave-cad-", dir=out_dir))
    umask = os.umask(0)
    os.umask(umask)
    written: list[pathlib.Path] = []
    try:
        parts: dict[str, Part] = {}
        report: dict = {
            "design": params.name,
            "wg_angle_deg": wg_angle_deg,
            "teeth": teeth,
            "parts": {},
        }
        for name, label in steps:
            if progress:
                progress(done, total, f"building {label}")
            try:
                if name.startswith("circular_spline"):
                    model = {
                        "circular_spline": "spatial",
                        "circular_spline_ruled": "ruled",
                        "circular_spline_planar": "planar",
                    }[name]
                    part = build_circular_spline(
                        result, model, teeth=teeth, wg_angle=phi_h, outer_radius=outer_radius
                    )
                elif name == "flexspline":
                    part = build_flexspline(result, wg_angle=phi_h, teeth=teeth)
                else:
                    part = build_wave_generator(result, wg_angle=phi_h)
            except StrainwaveError:
                raise
            except Exception as exc:  # noqa: BLE001 - OCC raises bare Standard_Failure subclasses
                raise CadError(f"building {label} failed: {type(exc).__name__}: {exc}") from None
            tick(f"built {label}")
            chk = check_solid(part)
            if not chk.ok:
                raise CadError(
                    f"{label} failed its check: valid={chk.valid} closed={chk.closed} "
                    f"solids={chk.solids} volume={chk.volume:.4f} mm^3 vs estimate "
                    f"{chk.estimate:.4f} mm^3 ({chk.relative_error:+.2e})"
                )
            report["parts"][name] = {
                "volume_mm3": chk.volume,
                "estimate_mm3": chk.estimate,
                "relative_error": chk.relative_error,
                "faces": chk.faces,
                "valid": chk.valid,
                "closed": chk.closed,
                "bbox_mm": occ.bbox(part.shape).tolist(),
            }
            parts[name] = part
            occ.write_step(part.shape, tmp / f"{name}.step")
            written.append(out_dir / f"{name}.step")
            tick(f"wrote {name}.step")
            if stl:
                _write_stl(part, tmp / f"{name}.stl")
                written.append(out_dir / f"{name}.stl")
                tick(f"wrote {name}.stl")
        _write_assembly(
            {
                "circular_spline": parts["circular_spline"],
                "flexspline": parts["flexspline"],
                "wave_generator": parts["wave_generator"],
            },
            tmp / "assembly.step",
        )
        written.append(out_dir / "assembly.step")
        tick("wrote assembly.step")
        (tmp / "cad_checks.json").write_text(json.dumps(report, indent=2), encoding="utf-8")
        written.append(out_dir / "cad_checks.json")
        for path in written:
            os.chmod(tmp / path.name, 0o666 & ~umask)
            os.replace(tmp / path.name, path)
        tick("done")
        return written
    except OSError as exc:
        raise CadError(f"writing CAD files to {out_dir} failed: {exc}") from None
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
