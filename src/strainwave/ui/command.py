"""``strainwave ui``: start the local web app and print its URL.

Imports only the standard library at module level (the CLI builds its parser on every run);
the web framework is imported when the command runs.
"""

from __future__ import annotations

import argparse
import sys
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ..params import DesignParams

__all__ = ["register", "cmd_ui", "DEFAULT_PORT"]

#: The port the app listens on unless ``--port`` says otherwise (0: any free port).
DEFAULT_PORT = 8765


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``strainwave ui [CONFIG.toml | --example NAME] [--port P] [--host H]``."""
    p = subparsers.add_parser(
        "ui",
        help="start the local web app (the ui extra)",
        description=(
            "Start the local web app on 127.0.0.1 and print its URL: edit a design, see the "
            "section table, the backlash map, the checks and the 3D circular spline."
        ),
    )
    p.add_argument("config", nargs="?", metavar="CONFIG.toml", help="design to start with")
    p.add_argument("--example", metavar="NAME", help="start from a built-in preset")
    p.add_argument(
        "--port", type=int, default=DEFAULT_PORT, help=f"port (default {DEFAULT_PORT}; 0: any)"
    )
    p.add_argument(
        "--host",
        default="127.0.0.1",
        help="address to listen on (default 127.0.0.1, this machine only); another address "
        "makes the app reachable from the network",
    )
    p.add_argument(
        "--no-cad-prewarm",
        action="store_true",
        help="do not start the CAD worker until the first 3D view is asked for",
    )
    p.set_defaults(func=cmd_ui)


def cmd_ui(args: argparse.Namespace) -> int:
    """Run the app until interrupted; return the exit status."""
    from ..errors import InputError, StrainwaveError

    if args.config and args.example:
        raise InputError("CONFIG", "give a design file or --example NAME, not both")
    if not 0 <= args.port <= 65535:
        raise InputError("--port", f"got {args.port}; must be 0..65535")
    try:
        from .app import create_app
        from .server import LOOPBACK, bind, serve, url_of
    except ImportError as exc:
        raise StrainwaveError(
            f"the web app needs the ui extra ({exc}); pip install 'strainwave[ui]'"
        ) from None
    from ..io.canonical import params_to_dict
    from ..io.config import load_preset

    initial_load: dict[str, str] = {}
    if args.config:
        params, initial_load = _read_design(args.config)
        source = args.config
    else:
        name = args.example or "seed-L80"
        params, source = load_preset(name), f"preset {name}"
    loopback = args.host in (LOOPBACK, "localhost", "::1")
    hosts = None if loopback else ["*"]
    app = create_app(
        params_to_dict(params),
        source=source,
        allowed_hosts=hosts,
        prewarm_cad=not args.no_cad_prewarm,
        initial_load=initial_load,
    )
    try:
        sock = bind(args.host, args.port)
    except OSError as exc:
        raise InputError(
            "--port", f"cannot listen on {args.host}:{args.port} ({exc.strerror}); try --port 0"
        ) from None
    url = url_of(sock)
    sys.stdout.write(f"strainwave ui: {source} at {url}/  (Ctrl-C stops it)\n")
    sys.stdout.flush()
    if not loopback:
        sys.stderr.write(f"strainwave ui: listening on {args.host}: reachable from the network\n")
    serve(app, sock)
    return 0


def _read_design(path: str) -> tuple[DesignParams, dict[str, str]]:
    """The design file's parameters and the load form values of its ``[load]`` table (which
    the loader has checked), so that the page starts with both; the file is read once."""
    import tomllib

    from ..io.config import loads_config
    from ..io.source import read_source
    from .loadview import form_from_table

    src = read_source(path)
    params = loads_config(src.text, src.name, src.base_dir)  # InputError for a bad file
    table = tomllib.loads(src.text).get("load")
    return params, form_from_table(table if isinstance(table, dict) else None)
