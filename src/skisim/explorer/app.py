"""The explorer's web application (Starlette, served by uvicorn): one page, its static assets
and a small JSON API, every route behind :class:`skisim.explorer.security.Guard` (Host, Origin,
token, body cap, request ids).

Endpoints (no endpoint takes a file path; the server writes only below its own temporary
folder):

``GET /``, ``GET /assets/{name}``
    The page and its files (``explorer/static/``, package data; ``vendor/plotly.min.js`` from
    the ``plotly`` wheel): nothing is fetched from anywhere else. The page carries the
    server's token in ``<meta name="skisim-token">``.
``GET /api/options``
    Presets, the default forms, the limits of the turn queue and the server's caps.
``POST /api/pressure``
    A Pressure form -> ``{"summary", "figures", "config"}``; bad input: status 422 with
    ``{"errors": {field: message}}`` (the CLI's ``error: ...`` line); a solver failure: 422
    with the message on ``"config"``.
``POST /api/pressure/limit``
    The largest Mx the snow holds at a Pressure form's load (the Mx slider's end).
``POST /api/pressure/download/{name}``
    ``config.toml``, ``summary.json`` or ``pressure.nc`` of a Pressure form.
``POST /api/ski``, ``POST /api/carve``, ``POST /api/compare``
    The Ski, Carving curve and Compare views (:mod:`skisim.explorer.workbench`), errors as above.
``POST /api/ski/dxf``, ``POST /api/ski/export/{name}``
    A plan form drawn in CAD into the Ski view; the shop files (:mod:`skisim.explorer.shop`).
``POST /api/turn``, ``GET /api/turn/{id}``, ``POST /api/turn/{id}/cancel``,
``GET /api/turn/{id}/turn.nc``, ``GET /api/turn/{id}/summary.json``
    Turn and course runs in worker processes (:class:`skisim.explorer.turns.TurnJobs`,
    :mod:`skisim.explorer.course`). Asking for a
    run's state counts as its page being alive, except with ``?watch=0``.

A route added to the list in :func:`create_app` inherits every check of the guard;
:func:`view_endpoint` turns a form -> dict function into a checked JSON endpoint.
"""

from __future__ import annotations

import contextlib
import json
import logging
import shutil
import tempfile
import threading
from importlib import resources
from pathlib import Path

from starlette.applications import Starlette
from starlette.concurrency import run_in_threadpool
from starlette.middleware import Middleware
from starlette.requests import Request
from starlette.responses import HTMLResponse, JSONResponse, Response
from starlette.routing import Route

from skisim.io.toml_text import config_toml

from . import limits, shop, workbench
from .limits import MAX_BODY_BYTES
from .pressure import (
    DEFAULT_FORM,
    FIELD_KEYS,
    FormError,
    error_message,
    field_error,
    holding_limit,
    pressure_result,
)
from .security import Guard, new_token
from .turns import MAX_QUEUED, MAX_RUNNING, MAX_SIMULATED_S, TURN_MODELS, TurnJobs

__all__ = ["MAX_BODY_BYTES", "create_app", "static_files", "view_endpoint"]

log = logging.getLogger("skisim.explorer")

#: Headers of every page and asset: nothing may be loaded from another origin (Plotly.js sets
#: inline styles on its own elements, hence the one relaxation for styles).
_SECURITY_HEADERS = {
    "Content-Security-Policy": "default-src 'self'; img-src 'self' data: blob:; "
                               "style-src 'self' 'unsafe-inline'; connect-src 'self'; "
                               "object-src 'none'; base-uri 'none'; frame-ancestors 'none'",
    "X-Content-Type-Options": "nosniff",
    "Cache-Control": "no-store",
}

_MEDIA_TYPES = {".html": "text/html; charset=utf-8", ".js": "text/javascript; charset=utf-8",
                ".css": "text/css; charset=utf-8"}
#: Where the page's token goes in ``index.html``.
_TOKEN_SLOT = 'name="skisim-token" content=""'


def static_files() -> dict[str, tuple[bytes, str]]:
    """The page's files by URL name (``app.js``, ``vendor/plotly.min.js``, ...): the package's
    ``static/`` folder and Plotly.js from the ``plotly`` wheel, read once."""
    files = {}
    root = resources.files("skisim.explorer") / "static"
    stack = [(root, "")]
    while stack:
        folder, prefix = stack.pop()
        for item in folder.iterdir():
            if item.is_dir():
                stack.append((item, f"{prefix}{item.name}/"))
            elif Path(item.name).suffix in _MEDIA_TYPES:
                files[prefix + item.name] = (item.read_bytes(),
                                             _MEDIA_TYPES[Path(item.name).suffix])
    try:
        plotly = resources.files("plotly") / "package_data" / "plotly.min.js"
        files["vendor/plotly.min.js"] = (plotly.read_bytes(), _MEDIA_TYPES[".js"])
    except (ModuleNotFoundError, FileNotFoundError):  # the page says the figures are missing
        log.warning("plotly is not installed: the explorer's figures cannot be drawn")
    return files


def _bad_request(field: str, message: str) -> JSONResponse:
    return JSONResponse({"errors": {field: message}}, status_code=422)


async def _form(request: Request, kind: str | None = None) -> dict:
    """The JSON form of a request, its shape checked against the form ``kind``
    (:func:`skisim.explorer.limits.check_form`); FormError when it is not one."""
    form = limits.parse_json(await request.body())
    if kind is not None:
        limits.check_form(form, kind)
    return form


def _solve(form: dict, view=pressure_result) -> dict:
    """``view(form)`` (default: the Pressure view) with the solver's failures turned into a
    message on ``config``."""
    from skisim.specs import SpecError

    try:
        return view(form)
    except FormError:
        raise
    except SpecError as exc:  # bad input found below the config (a spec's own check)
        raise field_error(exc, FIELD_KEYS + workbench.SKI_FIELD_KEYS) from None
    except RuntimeError as exc:
        if type(exc).__module__.startswith("skisim."):
            raise FormError({"config": error_message(exc)}) from None
        raise


def view_endpoint(view, kind: str | None):
    """A POST endpoint: the JSON form (shape ``kind``) -> ``view(form)`` in a worker thread ->
    JSON; bad input: 422 with the messages by field. Anything else raised is the server's own
    error (the guard logs it and answers 500 with a request id)."""
    async def endpoint(request: Request):
        try:
            form = await _form(request, kind)
            return JSONResponse(await run_in_threadpool(_solve, form, view))
        except FormError as exc:
            return JSONResponse({"errors": exc.errors}, status_code=422)
    return endpoint


def create_app(folder: str | Path | None = None, *, max_running: int = MAX_RUNNING,
               max_queued: int = MAX_QUEUED, abandon_after_s: float | None = None,
               allowed_hosts=()) -> Starlette:
    """The explorer as an ASGI application.

    Parameters
    ----------
    folder : path or None
        The server's own temporary folder (created; removed when the app shuts down if it was
        created here). None: a new one below the system's temporary folder.
    max_running, max_queued : int
        Limits of the turn queue (:class:`skisim.explorer.turns.TurnJobs`).
    abandon_after_s : float or None
        Cancel a turn run nobody polled for this long [s]; None: the default.
    allowed_hosts : iterable of str
        Host names the server answers to besides the loopback names and the address a
        request arrived on (:class:`skisim.explorer.security.Guard`).
    """
    from skisim.io.sections import import_section_modules

    # every config section registered now, in this thread: the request threads only read the
    # registry (registering while another thread resolves a config is a race)
    import_section_modules()
    owned = folder is None
    folder = Path(tempfile.mkdtemp(prefix="skisim-explorer-") if owned else folder)
    folder.mkdir(parents=True, exist_ok=True)
    options = {} if abandon_after_s is None else {"abandon_after_s": abandon_after_s}
    jobs = TurnJobs(folder, max_running=max_running, max_queued=max_queued, **options)

    files = static_files()
    token = new_token()
    index_html = files["index.html"][0].decode("utf-8").replace(
        _TOKEN_SLOT, f'name="skisim-token" content="{token}"')

    async def index(request: Request):
        return HTMLResponse(index_html, headers=_SECURITY_HEADERS)

    async def asset(request: Request):
        found = files.get(request.path_params["name"])
        if found is None or request.path_params["name"] == "index.html":
            return Response("not found", status_code=404)
        data, media_type = found
        return Response(data, media_type=media_type, headers=_SECURITY_HEADERS)

    async def api_options(request: Request):
        from skisim.data import SKI_PRESETS, SNOW_PRESETS
        from skisim.papers.reid2020_slalom import RACER_PRESETS

        from .course import DEFAULT_RACER_PRESET

        return JSONResponse({
            "ski_presets": list(SKI_PRESETS), "snow_presets": list(SNOW_PRESETS),
            "racer_presets": list(RACER_PRESETS), "racer_preset": DEFAULT_RACER_PRESET,
            "pressure_form": DEFAULT_FORM, "turn_models": list(TURN_MODELS),
            "turn_limits": {"max_running": jobs.max_running, "max_queued": jobs.max_queued,
                            "max_simulated_s": MAX_SIMULATED_S},
            "caps": {"max_body_bytes": limits.MAX_BODY_BYTES, "max_depth": limits.MAX_DEPTH,
                     "max_field_chars": limits.MAX_FIELD_CHARS,
                     "max_number_digits": limits.MAX_NUMBER_DIGITS,
                     "designs": [limits.MIN_DESIGNS, limits.MAX_DESIGNS],
                     "solver": limits.SOLVER_CAPS,
                     "max_output_cells": limits.MAX_OUTPUT_CELLS,
                     "course": {"max_gates": limits.MAX_COURSE_GATES,
                                "max_simulated_s": limits.MAX_COURSE_SIMULATED_S}},
        })

    async def api_pressure_download(request: Request):
        name = request.path_params["name"]
        if name not in ("config.toml", "summary.json", "pressure.nc"):
            return Response("not found", status_code=404)
        try:
            form = await _form(request, "pressure")
            if name == "config.toml":
                from .pressure import pressure_config

                cfg = await run_in_threadpool(pressure_config, form)
                body = config_toml(cfg, "skisim pressure config, written by skisim serve")
                return _download(body.encode(), name, "application/toml")
            result = await run_in_threadpool(_solve, form)
        except FormError as exc:
            return JSONResponse({"errors": exc.errors}, status_code=422)
        if name == "summary.json":
            return _download(json.dumps(result["summary"], indent=2).encode(), name,
                             "application/json")
        data = await run_in_threadpool(_pressure_netcdf, result["config"], folder)
        return _download(data, name, "application/x-netcdf")

    async def api_turn_status(request: Request):
        watching = request.query_params.get("watch", "1") != "0"
        # in a worker thread, like every call into the queue: its lock is never waited for on
        # the event loop (which serves every session)
        status = await run_in_threadpool(jobs.status, request.path_params["job_id"],
                                         watching=watching)
        return JSONResponse(status) if status else _bad_request("id", "error: unknown run")

    async def api_turn_cancel(request: Request):
        status = await run_in_threadpool(jobs.cancel, request.path_params["job_id"])
        return JSONResponse(status) if status else _bad_request("id", "error: unknown run")

    async def api_turn_netcdf(request: Request):
        path = await run_in_threadpool(jobs.netcdf_path, request.path_params["job_id"])
        if path is None:
            return Response("not found", status_code=404)
        return _download(path.read_bytes(), "turn.nc", "application/x-netcdf")

    async def api_turn_summary(request: Request):
        status = await run_in_threadpool(jobs.status, request.path_params["job_id"],
                                         watching=False)
        if status is None or status["state"] != "done":
            return Response("not found", status_code=404)
        return _download(json.dumps(status["result"]["summary"], indent=2).encode(),
                         "summary.json", "application/json")

    @contextlib.asynccontextmanager
    async def lifespan(app):
        # the first solve loads the statics (and compiles its kernels): do it before a page asks
        threading.Thread(target=_warm_up, name="skisim-explorer-warm-up", daemon=True).start()
        try:
            yield
        finally:
            jobs.close()
            if owned:
                shutil.rmtree(folder, ignore_errors=True)

    routes = [
        Route("/", index),
        Route("/assets/{name:path}", asset),
        Route("/api/options", api_options),
        Route("/api/pressure", view_endpoint(pressure_result, "pressure"), methods=["POST"]),
        Route("/api/pressure/limit", view_endpoint(holding_limit, "pressure"), methods=["POST"]),
        Route("/api/pressure/download/{name}", api_pressure_download, methods=["POST"]),
        Route("/api/ski", view_endpoint(workbench.ski_result, "ski"), methods=["POST"]),
        Route("/api/ski/text", view_endpoint(workbench.ski_text, "ski_text"), methods=["POST"]),
        Route("/api/carve", view_endpoint(workbench.carve_result, "pressure"), methods=["POST"]),
        Route("/api/compare", view_endpoint(workbench.compare_result, "compare"), methods=["POST"]),
        Route("/api/turn", view_endpoint(jobs.submit, "turn"), methods=["POST"]),
        Route("/api/turn/{job_id}", api_turn_status),
        Route("/api/turn/{job_id}/cancel", api_turn_cancel, methods=["POST"]),
        Route("/api/turn/{job_id}/turn.nc", api_turn_netcdf),
        Route("/api/turn/{job_id}/summary.json", api_turn_summary),
        *shop.routes(folder),   # DXF upload, export downloads (skisim.explorer.shop)
    ]
    guard = Middleware(Guard, token=token, max_body_bytes=MAX_BODY_BYTES,
                       allowed_hosts=allowed_hosts)
    app = Starlette(routes=routes, lifespan=lifespan, middleware=[guard])
    app.state.token = token
    app.state.jobs = jobs
    app.state.folder = folder
    return app


def _warm_up() -> None:
    from skisim.statics import use_compiled_kernels

    use_compiled_kernels()  # a server solves many times: load the compiled kernels now
    try:
        pressure_result(DEFAULT_FORM)
    except Exception:  # only a head start: a real request reports any failure itself
        log.exception("warming up the pressure view failed")


def _download(data: bytes, name: str, media_type: str) -> Response:
    return Response(data, media_type=media_type,
                    headers={"Content-Disposition": f'attachment; filename="{name}"',
                             "Cache-Control": "no-store"})


def _pressure_netcdf(cfg: dict, folder: Path) -> bytes:
    """The pressure case's NetCDF file, written in the server's folder and read back."""
    from skisim import api
    from skisim.io.results import write_netcdf

    _summary, ds = api.run("pressure", cfg)
    with tempfile.TemporaryDirectory(dir=folder) as scratch:
        path = write_netcdf(ds, Path(scratch) / "pressure.nc")
        return path.read_bytes()
