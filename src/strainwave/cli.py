"""Command-line interface: parse, load, call the library, write.  No numerics here.

Every failure prints one line ``strainwave: error: ...`` on stderr and exits non-zero; nothing
is written to the output directory unless the whole run succeeded (outputs are written to a
temporary sibling directory and moved into place at the end).
"""

from __future__ import annotations

import argparse
import math
import os
import shutil
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path

from . import __version__
from .errors import StrainwaveError

EXIT_INPUT = 2
EXIT_DESIGN = 3
EXIT_FAIL = 4


class _Progress:
    """A progress bar on stderr, shown only when stderr is a terminal."""

    def __init__(self, label: str) -> None:
        self.label = label
        self.on = sys.stderr.isatty()

    def __call__(self, done: int, total: int, what: str) -> None:
        if not self.on or total <= 0:
            return
        width = 30
        fill = int(width * done / total)
        sys.stderr.write(
            f"\r{self.label} [{'#' * fill}{'.' * (width - fill)}] {done}/{total} {what[:40]:<40}"
        )
        if done >= total:
            sys.stderr.write("\n")
        sys.stderr.flush()


def _load(args: argparse.Namespace) -> tuple[object, str]:
    from .io.config import load_config, load_preset, preset_text

    if getattr(args, "example", None):
        return load_preset(args.example), preset_text(args.example)
    if not args.config:
        raise _Usage("give a CONFIG.toml file or --example NAME (see `strainwave examples`)")
    path = Path(args.config)
    params = load_config(path)
    return params, path.read_text(encoding="utf-8")


class _Usage(Exception):
    pass


def _table(result: object) -> str:
    from .design import DesignResult

    assert isinstance(result, DesignResult)
    head = (
        f"{'sec':>3} {'l mm':>7} {'w0 mm':>7} {'theta2 deg':>10} {'e2 mm':>7} {'x2':>7} "
        f"{'ra2 mm':>8} {'rf2 mm':>8} {'fit um':>6} {'conjugate deg':>15} "
        f"{'mesh deg':>15} {'jmin um':>8} {'planar jmin':>11}"
    )
    lines = [f"strainwave {__version__}: {result.params.name}", head, "-" * len(head)]

    def iv(x: tuple[float, float] | None) -> str:
        return "none" if x is None else f"[{math.degrees(x[0]):.2f}, {math.degrees(x[1]):.2f}]"

    for s in result.sections:
        lines.append(
            f"{s.index:>3} {s.axial_position:7.2f} {s.w0:7.4f} {math.degrees(s.theta2):10.4f} "
            f"{s.space_width:7.4f} {s.x2:7.4f} {s.profile.tip_radius:8.4f} "
            f"{s.profile.root_radius:8.4f} {s.fit_max_deviation * 1e3:6.2f} "
            f"{iv(s.conjugate_interval[1]):>15} {iv(s.flanks[1].mesh_interval):>15} "
            f"{s.flanks[1].min_backlash * 1e3:8.2f} {s.planar_flanks[1].min_backlash * 1e3:11.2f}"
        )
    z = result.meshing_zone
    pl = result.planar
    lines.append(
        f"planar design: section {pl.reference_section} profile everywhere, theta2 = "
        f"{math.degrees(pl.profile.theta2_right):.4f} deg, x2 = {pl.x2:.4f}"
    )
    ratio = z["spatial"] / z["planar"] if z["planar"] > 0 else math.inf
    lines.append(
        f"meshing zone (right flank): spatial {math.degrees(z['spatial']):.2f} deg, "
        f"planar {math.degrees(z['planar']):.2f} deg, ratio {ratio:.2f}"
    )
    ep, epp = result.engaged_pairs_spatial, result.engaged_pairs_planar
    lines.append(
        f"engaged tooth pairs (any section, both waves): spatial {ep['min']}-{ep['max']}, "
        f"planar {epp['min']}-{epp['max']}"
    )
    return "\n".join(lines)


def _commit_dir(tmp: Path, out: Path) -> None:
    """Move the finished files from ``tmp`` into ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    for item in sorted(tmp.iterdir()):
        dest = out / item.name
        if dest.is_dir() and item.is_dir():
            shutil.rmtree(dest)
        os.replace(item, dest)
    shutil.rmtree(tmp, ignore_errors=True)


def _with_tmp(out: Path, work: Callable[[Path], None]) -> None:
    out = out.resolve()
    parent = out.parent
    parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.", dir=parent))
    try:
        work(tmp)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    _commit_dir(tmp, out)


def cmd_design(args: argparse.Namespace) -> int:
    from .design import design
    from .io.results import dumps_result

    params, text = _load(args)
    result = design(params, progress=_Progress("design"))  # type: ignore[arg-type]
    notes: list[str] = []

    def work(tmp: Path) -> None:
        (tmp / "results.json").write_text(dumps_result(result), encoding="utf-8")
        (tmp / "input.toml").write_text(text, encoding="utf-8")
        # the solids first, so that the bundle's manifest (written last) lists them too
        if args.cad:
            _solids(args, params, result, tmp)

        if not args.no_bundle:
            try:
                from .report.bundle import write_bundle  # optional extra
            except ImportError as exc:
                notes.append(f"bundle skipped ({exc}); install strainwave[plot]")
            else:
                write_bundle(result, tmp, input_text=text, progress=_Progress("bundle"))

    _with_tmp(Path(args.out), work)
    print(_table(result))
    for n in notes:
        print(f"note: {n}")
    print(f"wrote {Path(args.out) / 'results.json'}")
    return 0


def _solids(args: argparse.Namespace, params: object, result: object, out: Path) -> None:
    from .cad.entry import run_cad_checked

    run_cad_checked(
        params,
        result,
        out,
        teeth=args.teeth,
        wg_angle_deg=args.wg_angle,
        progress=_Progress("cad"),
    )


def cmd_cad(args: argparse.Namespace) -> int:
    from .design import design

    params, _ = _load(args)
    result = design(params)  # type: ignore[arg-type]
    _with_tmp(Path(args.out), lambda tmp: _solids(args, params, result, tmp))
    print(f"wrote CAD files to {args.out}")
    return 0


def cmd_examples(args: argparse.Namespace) -> int:
    from .io.config import preset_names, preset_text

    if args.show:
        sys.stdout.write(preset_text(args.show))
        return 0
    for name in preset_names():
        first = preset_text(name).splitlines()[0].lstrip("# ").strip()
        print(f"{name:<22} {first}")
    print("\nrun one:   strainwave design --example NAME --out DIR")
    print("copy one:  strainwave examples --show NAME > my.toml")
    return 0


def cmd_verify(args: argparse.Namespace) -> int:
    from .verify import run_all

    results = run_all()
    width = max(len(c.name) for c in results)
    bad = 0
    for c in results:
        status = "PASS" if c.passed else "FAIL"
        bad += not c.passed
        extra = f"  ({c.detail})" if c.detail else ""
        print(f"{status}  {c.name:<{width}}  {c.value: .3e} (tol {c.tolerance:g}) {c.unit}{extra}")
    print(f"{len(results) - bad} passed, {bad} failed")
    return 0 if bad == 0 else EXIT_FAIL


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # type: ignore[override]
        raise _Usage(message)


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(
        prog="strainwave",
        description="Spatial circular-spline tooth profiles for cup-type strain wave gears.",
    )
    p.add_argument("--version", action="version", version=f"strainwave {__version__}")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    def src(sp: argparse.ArgumentParser) -> None:
        sp.add_argument("config", nargs="?", help="design file (TOML)")
        sp.add_argument("--example", metavar="NAME", help="use a built-in preset instead")
        sp.add_argument("--out", required=True, metavar="DIR", help="output directory")
        sp.add_argument(
            "--teeth",
            type=int,
            default=None,
            metavar="K",
            help="CAD: build only K teeth around the meshing zone",
        )
        sp.add_argument(
            "--wg-angle",
            type=float,
            default=0.0,
            metavar="DEG",
            help="CAD: wave-generator angle of the deformed flexspline",
        )

    d = sub.add_parser("design", help="compute a design and write results")
    src(d)
    d.add_argument("--cad", action="store_true", help="also build the solids (cad extra)")
    d.add_argument("--no-bundle", action="store_true", help="write results.json only")
    d.set_defaults(func=cmd_design)
    c = sub.add_parser("cad", help="build the solids (STEP/STL) of a design")
    src(c)
    c.set_defaults(func=cmd_cad)
    e = sub.add_parser("examples", help="list presets; --show NAME prints one as TOML")
    e.add_argument("--show", metavar="NAME")
    e.set_defaults(func=cmd_examples)
    v = sub.add_parser("verify", help="run the built-in verification cases")
    v.set_defaults(func=cmd_verify)
    return p


def main(argv: list[str] | None = None) -> int:
    from .errors import DesignError, InputError

    try:
        args = build_parser().parse_args(argv)
        if getattr(args, "teeth", None) is not None and args.teeth < 1:
            raise InputError("--teeth", f"got {args.teeth}; must be a positive tooth count")
        return int(args.func(args))
    except (_Usage, InputError) as exc:
        print(f"strainwave: error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    except DesignError as exc:
        print(f"strainwave: design error: {exc}", file=sys.stderr)
        return EXIT_DESIGN
    except StrainwaveError as exc:
        print(f"strainwave: error: {exc}", file=sys.stderr)
        return EXIT_FAIL
    except BrokenPipeError:
        sys.stderr.close()  # the reader (e.g. `head`) went away: not an error of ours
        return 0
    except KeyboardInterrupt:
        print("strainwave: interrupted", file=sys.stderr)
        return 130
    except OSError as exc:
        print(f"strainwave: error: {exc}", file=sys.stderr)
        return EXIT_FAIL
    except Exception as exc:  # a bug of ours: one line, the traceback only on request
        if os.environ.get("STRAINWAVE_DEBUG"):
            raise
        print(
            f"strainwave: internal error: {type(exc).__name__}: {exc} (please report it; "
            "set STRAINWAVE_DEBUG=1 for the traceback)",
            file=sys.stderr,
        )
        return EXIT_FAIL


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
