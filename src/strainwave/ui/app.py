"""The ASGI app of ``strainwave ui``: one page, its static files and a JSON API.

The server keeps no per-user state: the page holds the form values and sends them with every
request, the URL holds the design (``?s=TOKEN``, :mod:`strainwave.ui.state`), and long jobs are
reached only through their unguessable ids (:mod:`strainwave.ui.jobs`).  Two browser sessions
therefore cannot see each other's designs.  The one shared thing is a small cache of designs
keyed by their canonical dict (a pure function's memo).

Routes
------
``GET /``                          the page
``GET /static/...``                its JS / CSS / three.js (files inside the package only)
``GET /vendor/plotly.min.js``      plotly.js as shipped by the ``plotly`` package
``GET /api/spec``                  the form, generated from the field spec
``GET /api/presets``               preset names
``GET /api/init?s=|example=``      form values of a token, a preset or the server's design
                                   (and the load form's, ``load.KEY=TEXT``)
``POST /api/design``               ``{"values": {...}, "curves": [...]}`` -> the error, or the
                                   design's views (``curves``: the backlash curves to send)
                                   (the quick design: no kinematics spread, no FS-shift
                                   variant; ``complete`` false)
``POST /api/checks``               ``{"values": ...}`` -> every coded check (the quick design
                                   plus the kinematics spread: SW-KIN-001)
``POST /api/snapshot``             ``{"values", "section", "phase"}`` -> the meshing snapshot
``GET /api/load-spec``             the load form (the ``[load]`` fields of the spec)
``GET /api/design-file?s=``        the annotated design file (TOML) of a token, with a
                                   ``[load]`` table of the ``load.KEY=TEXT`` parameters
``POST /api/measured?waves=&name=`` a measured-data CSV (body, <= 256 KiB) -> inline data
``POST /api/jobs``                 ``{"kind": "bundle"|"cad"|"load", "values": ..., ...}`` -> job id
``GET /api/jobs/{id}``             progress;  ``POST /api/jobs/{id}/cancel``
``GET /api/jobs/{id}/file``        the bundle zip / STEP file;  ``.../mesh/{part}`` the mesh
"""

from __future__ import annotations

import json
import math
import re
import tempfile
import threading
import time
import zipfile
from collections import OrderedDict
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from importlib import resources
from pathlib import Path
from typing import Any

from starlette.applications import Starlette
from starlette.concurrency import run_in_threadpool
from starlette.middleware import Middleware
from starlette.middleware.trustedhost import TrustedHostMiddleware
from starlette.requests import Request
from starlette.responses import FileResponse, JSONResponse, Response
from starlette.routing import Mount, Route
from starlette.staticfiles import StaticFiles

from ..errors import DesignError, InputError
from ..io.canonical import annotated_toml, params_to_dict
from ..io.config import load_preset, preset_names
from ..params import DesignParams
from . import form, loadview, state, views
from .jobs import Job, JobManager

__all__ = ["create_app", "Designer", "STATIC_DIR", "MAX_BODY", "MAX_CSV"]

STATIC_DIR = Path(str(resources.files("strainwave.ui") / "static"))
#: bytes of a JSON request body accepted
MAX_BODY = 4 * 1024 * 1024
#: bytes of an uploaded measured-data CSV accepted
MAX_CSV = 256 * 1024
_SAFE_NAME = re.compile(r"[^A-Za-z0-9._-]+")
_NO_STORE = {"Cache-Control": "no-store"}
#: the page may talk to its own server only (and draws blobs / data URLs of its own)
CSP = (
    "default-src 'self'; script-src 'self'; style-src 'self' 'unsafe-inline'; "
    "img-src 'self' data: blob:; connect-src 'self'; worker-src 'self' blob:; "
    "frame-ancestors 'none'; base-uri 'none'; form-action 'none'"
)


class Designer:
    """``design(params)`` with a small memo keyed by the canonical design dict.

    ``extras=False`` asks for the quick design (:func:`strainwave.design.design`'s
    ``extras``: no kinematics spread, no FS-shift variant unless chosen); a memoised full
    design serves it too (it holds everything the quick one does, the same numbers).
    """

    def __init__(self, size: int = 6) -> None:
        self._cache: OrderedDict[str, Any] = OrderedDict()
        self._lock = threading.Lock()
        self._size = size
        #: designs computed (not served from the memo): the tests read it
        self.computed = 0

    @staticmethod
    def key(params: DesignParams) -> str:
        """Cache key of a design: its canonical dict as compact, sorted JSON."""
        return json.dumps(params_to_dict(params), sort_keys=True, separators=(",", ":"))

    def __call__(self, params: DesignParams, extras: bool = True) -> tuple[Any, float, bool]:
        """(result, seconds, from the memo)."""
        from ..design import design

        base = self.key(params)
        full, quick = "full:" + base, "quick:" + base
        k = full if extras else quick
        with self._lock:
            for hit in (full,) if extras else (full, quick):
                if hit in self._cache:
                    self._cache.move_to_end(hit)
                    return self._cache[hit], 0.0, True
        t = time.perf_counter()
        result = design(params, extras=extras)
        dt = time.perf_counter() - t
        with self._lock:
            self.computed += 1
            self._cache[k] = result
            while len(self._cache) > self._size:
                self._cache.popitem(last=False)
        return result, dt, False


def _json(data: Any, status: int = 200) -> JSONResponse:
    return JSONResponse(data, status_code=status, headers=_NO_STORE)


def _error(status: int, message: str, parameter: str | None = None) -> JSONResponse:
    return _json({"ok": False, "error": {"message": message, "parameter": parameter}}, status)


async def _body(request: Request, limit: int) -> bytes | None:
    """The request body, or None if it is larger than ``limit`` bytes."""
    size = request.headers.get("content-length")
    if size is not None and (not size.isdigit() or int(size) > limit):
        return None
    chunks, n = [], 0
    async for chunk in request.stream():
        n += len(chunk)
        if n > limit:
            return None
        chunks.append(chunk)
    return b"".join(chunks)


async def _json_body(request: Request) -> Any:
    if request.headers.get("content-type", "").split(";")[0].strip() != "application/json":
        raise InputError("request", "must be application/json")
    raw = await _body(request, MAX_BODY)
    if raw is None:
        raise InputError("request", f"body larger than {MAX_BODY} bytes")
    try:
        return json.loads(raw.decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError):
        raise InputError("request", "not JSON") from None


def _canonical_flat(params: DesignParams) -> dict[str, Any]:
    return form.flatten(params_to_dict(params))


def create_app(
    initial: dict[str, Any] | None = None,
    *,
    source: str = "preset seed-L80",
    allowed_hosts: list[str] | None = None,
    prewarm_cad: bool = False,
    initial_load: dict[str, str] | None = None,
) -> Starlette:
    """The app; ``initial`` is the design dict the page starts with (default seed-L80).

    ``allowed_hosts``: Host header values accepted (default the loopback names: a page on
    another site that rebinds its DNS name to 127.0.0.1 is refused).  ``prewarm_cad``: start
    the CAD worker with the server.  ``initial_load``: the load form's values the page starts
    with (flat ``load.*`` keys, e.g. a design file's ``[load]`` table).
    """
    if initial is None:
        initial = params_to_dict(load_preset("seed-L80"))
    start_values = form.flatten(initial)
    designer = Designer()
    jobs = JobManager()

    @asynccontextmanager
    async def lifespan(app: Starlette) -> AsyncIterator[None]:
        if prewarm_cad:
            jobs.prewarm()
        try:
            yield
        finally:
            await run_in_threadpool(jobs.close)

    async def index(request: Request) -> Response:
        return FileResponse(
            STATIC_DIR / "index.html",
            headers={**_NO_STORE, "Content-Security-Policy": CSP, "X-Frame-Options": "DENY"},
        )

    async def plotly_js(request: Request) -> Response:
        import plotly

        path = Path(plotly.__file__).parent / "package_data" / "plotly.min.js"
        return FileResponse(path, media_type="text/javascript")

    async def api_spec(request: Request) -> Response:
        return _json(form.form_spec())

    async def api_load_spec(request: Request) -> Response:
        return _json(loadview.load_form_spec())

    async def api_presets(request: Request) -> Response:
        return _json({"presets": preset_names()})

    start_load = dict(initial_load or {})

    def _init(token: str | None, example: str | None, load: dict[str, str]) -> dict[str, Any]:
        if token:
            return {"values": form.flatten(state.decode(token)), "source": "link", "load": load}
        if example:
            return {
                "values": _canonical_flat(load_preset(example)),
                "source": f"preset {example}",
                "load": load,
            }
        return {"values": dict(start_values), "source": source, "load": load or start_load}

    async def api_init(request: Request) -> Response:
        q = request.query_params
        try:
            load = loadview.form_from_query(q)
            data = await run_in_threadpool(_init, q.get("s"), q.get("example"), load)
        except InputError as exc:
            return _error(400, str(exc), exc.parameter)
        return _json({"ok": True, **data})

    def _design(values: Any, curves: Any = None) -> dict[str, Any]:
        t0 = time.perf_counter()
        if curves is None:
            curves = views.CURVE_KEYS
        if not isinstance(curves, list | tuple) or not set(curves) <= set(views.CURVE_KEYS):
            raise InputError("curves", f"got {curves!r}; valid: {', '.join(views.CURVE_KEYS)}")
        v = form.validate(values)
        shown = form.applicable(values if isinstance(values, dict) else {})
        if v.params is None:
            return {"ok": False, "error": v.error, "applicable": shown}
        t1 = time.perf_counter()
        try:
            result, dt, memo = designer(v.params, extras=False)
            t2 = time.perf_counter()
            view = views.result_view(result, curves)
        except (DesignError, InputError) as exc:
            kind = "design" if isinstance(exc, DesignError) else "input"
            return {"ok": False, "error": form.error_json(exc, kind), "applicable": shown}
        canonical = params_to_dict(v.params)
        t3 = time.perf_counter()
        return {
            "ok": True,
            "error": None,
            "applicable": shown,
            "result": view,
            "token": state.encode(canonical),
            "complete": all(s.kinematics_spread for s in result.sections),
            "design_s": round(dt, 4),
            "memo": memo,
            "server_s": round(time.perf_counter() - t0, 4),
            "server_parts_s": {
                "validate": round(t1 - t0, 4),
                "design": round(t2 - t1, 4),
                "views": round(t3 - t2, 4),
            },
        }

    def _checks(values: Any) -> dict[str, Any]:
        v = form.validate(values)
        if v.params is None:
            return {"ok": False, "error": v.error}
        params = v.params
        try:
            result, _, _ = designer(params, extras=False)
            full = views.complete_result(result, lambda: designer(params)[0])
        except (DesignError, InputError) as exc:
            kind = "design" if isinstance(exc, DesignError) else "input"
            return {"ok": False, "error": form.error_json(exc, kind)}
        return {"ok": True, "checks": views.checks_view(full)}

    async def api_checks(request: Request) -> Response:
        try:
            body = await _json_body(request)
        except InputError as exc:
            return _error(400, str(exc), exc.parameter)
        values = body.get("values") if isinstance(body, dict) else None
        return _json(await run_in_threadpool(_checks, values))

    def _snapshot(body: Any) -> dict[str, Any]:
        from .snapshot import snapshot_view

        if not isinstance(body, dict):
            raise InputError("request", "must be a JSON object")
        v = form.validate(body.get("values"))
        if v.params is None:
            return {"ok": False, "error": v.error}
        try:
            result, _, _ = designer(v.params, extras=False)
        except (DesignError, InputError) as exc:
            kind = "design" if isinstance(exc, DesignError) else "input"
            return {"ok": False, "error": form.error_json(exc, kind)}
        view = snapshot_view(result, body.get("section", 1), body.get("phase", 0))
        return {"ok": True, "snapshot": view}

    async def api_snapshot(request: Request) -> Response:
        try:
            body = await _json_body(request)
            data = await run_in_threadpool(_snapshot, body)
        except InputError as exc:
            return _error(400, str(exc), exc.parameter)
        return _json(data)

    async def api_design(request: Request) -> Response:
        try:
            body = await _json_body(request)
        except InputError as exc:
            return _error(400, str(exc), exc.parameter)
        values = body.get("values") if isinstance(body, dict) else None
        curves = body.get("curves") if isinstance(body, dict) else None
        try:
            return _json(await run_in_threadpool(_design, values, curves))
        except InputError as exc:
            return _error(400, str(exc), exc.parameter)

    def _design_file(token: str, load: dict[str, str]) -> tuple[str, str]:
        v = form.validate(form.flatten(state.decode(token)))
        if v.params is None:
            assert v.error is not None
            raise InputError(v.error["parameter"] or "design", v.error["message"])
        text = annotated_toml(
            params_to_dict(v.params),
            "# strainwave design file, downloaded from `strainwave ui`\n"
            "# run it: strainwave design THIS.toml --out results",
        )
        extra = loadview.load_file_text(load)  # the load form's inputs, if any were given
        if extra:
            text += "\n" + extra
        return text, _SAFE_NAME.sub("_", v.params.name)[:64] or "design"

    async def api_design_file(request: Request) -> Response:
        q = request.query_params
        try:
            load = loadview.form_from_query(q)
            text, name = await run_in_threadpool(_design_file, q.get("s", ""), load)
        except InputError as exc:
            return _error(400, str(exc), exc.parameter)
        return Response(
            text,
            media_type="application/toml",
            headers={**_NO_STORE, "Content-Disposition": f'attachment; filename="{name}.toml"'},
        )

    def _measured(raw: bytes, name: str, waves: int) -> dict[str, Any]:
        from ..io.measured import read_measured_csv

        with tempfile.TemporaryDirectory(prefix="strainwave-upload-") as d:
            path = Path(d) / name
            path.write_bytes(raw)
            data = read_measured_csv(path, waves)
        return {
            "position_mm": list(data["measured_positions"]),
            "phi_deg": [float(f"{math.degrees(a):.15g}") for a in data["measured_angles"]],
            "w_mm": [list(r) for r in data["measured_w"]],
        }

    async def api_measured(request: Request) -> Response:
        q = request.query_params
        name = _SAFE_NAME.sub("_", Path(q.get("name", "measured.csv")).name)[:64]
        if not name.lower().endswith(".csv"):
            name += ".csv"
        waves_text = q.get("waves", "2")
        if waves_text not in ("2", "3"):
            return _error(400, f"waves: got {waves_text!r}; must be 2 or 3", "gear.wave_count")
        raw = await _body(request, MAX_CSV)
        if raw is None:
            return _error(
                413,
                f"{form.FILE_KEY}: the CSV is larger than {MAX_CSV // 1024} KiB",
                "wave_generator.measured_data",
            )
        try:
            value = await run_in_threadpool(_measured, raw, name, int(waves_text))
        except InputError as exc:
            return _error(400, str(exc), "wave_generator.measured_data")
        return _json({"ok": True, "value": value, "name": name})

    def _bundle_work(params: DesignParams) -> Any:
        def work(job: Job) -> tuple[Path, str]:
            from ..io.results import dumps_result
            from ..report.bundle import write_bundle

            job.progress(0, 1, "designing")
            result, _, _ = designer(params)
            out = job.dir / "bundle"
            out.mkdir()
            text = annotated_toml(params_to_dict(params))
            (out / "results.json").write_text(dumps_result(result), encoding="utf-8")
            (out / "input.toml").write_text(text, encoding="utf-8")
            write_bundle(result, out, input_text=text, progress=job.progress)
            name = _SAFE_NAME.sub("_", params.name)[:64] or "design"
            path = job.dir / f"{name}-bundle.zip"
            with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
                for f in sorted(out.rglob("*")):
                    if f.is_file():
                        z.write(f, f"{name}/{f.relative_to(out).as_posix()}")
            return path, path.name

        return work

    async def api_jobs(request: Request) -> Response:
        try:
            body = await _json_body(request)
            if not isinstance(body, dict):
                raise InputError("request", "must be a JSON object")
            v = await run_in_threadpool(form.validate, body.get("values"))
            if v.params is None:
                return _json({"ok": False, "error": v.error}, 400)
            kind = body.get("kind")
            if kind == "bundle":
                job = jobs.submit_thread("bundle", _bundle_work(v.params))
            elif kind == "cad":
                job = _submit_cad(v.params, body)
            elif kind == "load":
                job = _submit_load(v.params, body)
            else:
                raise InputError("kind", f"got {kind!r}; valid kinds are 'bundle', 'cad', 'load'")
        except InputError as exc:
            return _error(400, str(exc), exc.parameter)
        return _json({"ok": True, "job": job.public()})

    def _submit_load(params: DesignParams, body: dict[str, Any]) -> Job:
        try:
            import skfem  # noqa: F401
        except ImportError:
            raise InputError("load", "the load rating needs scikit-fem: strainwave[load]") from None
        lp = loadview.load_params(body.get("load", {}))  # InputError naming the [load] key
        return jobs.submit_thread("load", loadview.load_work(designer, params, lp))

    def _submit_cad(params: DesignParams, body: dict[str, Any]) -> Job:
        from .cadworker import PARTS

        z1 = params.gear.tooth_count_flexspline
        teeth = body.get("teeth")
        if teeth is not None and (
            isinstance(teeth, bool) or not isinstance(teeth, int) or not 1 <= teeth < z1
        ):
            raise InputError(
                "teeth", f"got {teeth!r}; must be a whole number of teeth from 1 to {z1 - 1}"
            )
        parts = body.get("parts", ["circular_spline"])
        if not isinstance(parts, list) or not parts or any(p not in PARTS for p in parts):
            raise InputError("parts", f"got {parts!r}; valid parts are {', '.join(PARTS)}")
        parts = [p for p in PARTS if p in parts]
        result, _, _ = designer(params, extras=False)  # the page's design, from the memo
        return jobs.submit_cad(result, teeth, parts)

    def _job(request: Request) -> Job | None:
        return jobs.get(request.path_params["job_id"])

    async def api_job(request: Request) -> Response:
        job = _job(request)
        if job is None:
            return _error(404, "no such job")
        return _json({"ok": True, "job": job.public()})

    async def api_job_cancel(request: Request) -> Response:
        job = jobs.cancel(request.path_params["job_id"])
        if job is None:
            return _error(404, "no such job")
        return _json({"ok": True, "job": job.public()})

    async def api_job_file(request: Request) -> Response:
        job = _job(request)
        if job is None or job.file is None:
            return _error(404, "no such file")
        return FileResponse(job.file, filename=job.file_name, headers=_NO_STORE)

    async def api_job_mesh(request: Request) -> Response:
        job = _job(request)
        part = request.path_params["part"]
        if job is None or part not in job.meshes:
            return _error(404, "no such mesh")
        v, t, _ = job.meshes[part]
        head = (len(v) // 12).to_bytes(4, "little") + (len(t) // 12).to_bytes(4, "little")
        return Response(head + v + t, media_type="application/octet-stream", headers=_NO_STORE)

    async def not_found(request: Request, exc: Exception) -> Response:
        return _error(404, "not found")

    routes = [
        Route("/", index),
        Route("/vendor/plotly.min.js", plotly_js),
        Route("/api/spec", api_spec),
        Route("/api/load-spec", api_load_spec),
        Route("/api/checks", api_checks, methods=["POST"]),
        Route("/api/snapshot", api_snapshot, methods=["POST"]),
        Route("/api/presets", api_presets),
        Route("/api/init", api_init),
        Route("/api/design", api_design, methods=["POST"]),
        Route("/api/design-file", api_design_file),
        Route("/api/measured", api_measured, methods=["POST"]),
        Route("/api/jobs", api_jobs, methods=["POST"]),
        Route("/api/jobs/{job_id}", api_job),
        Route("/api/jobs/{job_id}/cancel", api_job_cancel, methods=["POST"]),
        Route("/api/jobs/{job_id}/file", api_job_file),
        Route("/api/jobs/{job_id}/mesh/{part}", api_job_mesh),
        Mount("/static", StaticFiles(directory=STATIC_DIR, follow_symlink=False), name="static"),
    ]
    hosts = allowed_hosts or ["127.0.0.1", "localhost", "[::1]", "::1"]
    app = Starlette(
        routes=routes,
        middleware=[Middleware(TrustedHostMiddleware, allowed_hosts=hosts)],
        exception_handlers={404: not_found},
        lifespan=lifespan,
    )
    app.state.designer = designer
    app.state.jobs = jobs
    return app
