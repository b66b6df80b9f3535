"""The Starlette application of ``strainwave serve``: the page, its static files and a JSON API.

Safety: the browser never sends a path. What the server reads is its own package files and the
design file named on the command line; what it writes is that file (``Save to file``, after the page
asked) or a file in the ``--out`` folder named from the design's name (letters, digits, ``.-_``
only), never overwriting one unless the page says so. Every design arrives as a design-file dict
and is validated by the design-file parser; every request body is a JSON object of bounded size.
A bad request gets ``{"error": {"key", "message", "line"}}`` with status 400 (malformed request)
or 422 (a design or value that breaks a rule); an unexpected failure gets status 500 and one line,
never a traceback.

API (all JSON unless said): ``GET /api/schema``; ``POST /api/evaluate {design}``;
``POST /api/sensitivity {design}`` (the gap with r and w_0 moved by -+0.1 %, worked out in a
process of its own, so that an edit made meanwhile is not slowed by it holding the interpreter);
``POST /api/parse {text}`` (an uploaded design file); ``POST /api/toml {design}`` (the TOML text,
as a download); ``POST /api/save {design, target: "file"|"out", overwrite}``;
``POST /api/jobs {kind: optimise|report|exports|analyse, design, method, max_evaluations}``;
``GET|DELETE /api/jobs/{id}``; ``GET /api/jobs/{id}/file`` (the result, a download);
``POST /api/jobs/{id}/save`` (a copy of the result into ``--out``).
"""

from __future__ import annotations

import asyncio
import contextlib
import functools
import json
import multiprocessing
import os
import shutil
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path

import orjson
from starlette.applications import Starlette
from starlette.concurrency import run_in_threadpool
from starlette.exceptions import HTTPException
from starlette.requests import Request
from starlette.responses import FileResponse, JSONResponse, Response
from starlette.routing import Mount, Route
from starlette.staticfiles import StaticFiles

from strainwave.design.files import design_from_file, read_design_file
from strainwave.errors import DesignError, GeometryError
from strainwave.memory import retain_freed_memory
from strainwave.web import service
from strainwave.web.jobs import Jobs
from strainwave.web.schema import describe

STATIC = Path(__file__).resolve().parent / "static"
#: Largest request body (bytes): a design with room to spare.
MAX_BODY = 256 * 1024


class FastJSONResponse(JSONResponse):
    """A live update's answer (~45 kB, mostly plot numbers) encoded by orjson: a twelfth of the
    standard library's time (0.26 against 3.2 ms CPU on the example). NaN is written as null, as
    the page reads it. Only for answers the server composes itself (orjson refuses integers beyond
    64 bits, which a user's text could hold)."""

    def render(self, content) -> bytes:
        return orjson.dumps(content)


class BadRequest(Exception):
    """A request that is not what the API takes (status 400)."""


def _error(status: int, message: str, key: str = "") -> JSONResponse:
    line = f"{key}: {message}" if key else message
    return JSONResponse({"error": {"key": key, "message": message, "line": line}}, status_code=status)


async def _body(request: Request) -> dict:
    declared = request.headers.get("content-length")
    if declared is not None and (not declared.isdigit() or int(declared) > MAX_BODY):
        raise BadRequest(f"the request body is larger than {MAX_BODY // 1024} KiB")
    raw = b""
    async for chunk in request.stream():
        raw += chunk
        if len(raw) > MAX_BODY:
            raise BadRequest(f"the request body is larger than {MAX_BODY // 1024} KiB")
    try:
        body = json.loads(raw or b"null")
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise BadRequest(f"the request body is not JSON: {exc}") from None
    except RecursionError:
        raise BadRequest("the request body nests too deeply (a design is two levels of tables)") from None
    if not isinstance(body, dict):
        raise BadRequest("the request body must be a JSON object")
    return body


def _unique(folder: Path, stem: str, suffix: str) -> Path:
    path = folder / f"{stem}{suffix}"
    n = 2
    while path.exists():
        path = folder / f"{stem}-{n}{suffix}"
        n += 1
    return path


def _sensitivity_worker_setup() -> None:
    """The sensitivity worker keeps freed memory, and yields the CPU to the evaluation of a new edit:
    a sensitivity still running for a design the user has edited since is worth less than the edit."""
    retain_freed_memory()
    if hasattr(os, "nice"):
        os.nice(10)


def create_app(file: Path | None = None, out: Path | None = None) -> Starlette:
    """The application for the design file ``file`` (None: the paper's example, read only) and the
    output folder ``out`` (None: saving on the server is off; downloads still work)."""
    from strainwave.design.files import example_path
    source = Path(file) if file is not None else example_path()
    read = read_design_file(source)
    design_from_file(read)
    # The page edits the file as the user wrote it (every section, optional keys left out stay out).
    initial = read.table
    rule = service.FileRule(source.resolve().parent, service.file_keys(initial))
    design_of = functools.partial(service.design_of, files=rule)
    jobs = Jobs()
    retain_freed_memory()       # each edit's evaluation reuses the last one's freed temporaries
    # The gap sensitivity (four envelope runs, asked for once the edits pause) in one worker process,
    # started when first needed: in a thread it would share the interpreter's lock with the
    # evaluation of an edit made meanwhile (up to twice that update's time where a core is free).
    workers: list[ProcessPoolExecutor] = []

    def sensitivity_worker() -> ProcessPoolExecutor:
        if not workers:
            workers.append(ProcessPoolExecutor(max_workers=1, mp_context=multiprocessing.get_context("spawn"),
                                               initializer=_sensitivity_worker_setup))
        return workers[0]

    async def index(request):
        return FileResponse(STATIC / "index.html", headers={"Cache-Control": "no-cache"})

    async def schema(request):
        return JSONResponse({**describe(), "design": initial,
                             "file": str(file) if file is not None else None,
                             "out": str(out) if out is not None else None})

    async def evaluate(request):
        start = time.perf_counter()
        body = await _body(request)
        response = FastJSONResponse(await run_in_threadpool(service.live_view, body.get("design"), rule))
        # The handler's whole time (body read, thread hand-over, live view, encoding): the page's
        # latency bookkeeping tells the server's share from the network's with it.
        response.headers["Server-Timing"] = f"handler;dur={1e3 * (time.perf_counter() - start):.2f}"
        return response

    async def sensitivity(request):
        body = await _body(request)
        for attempt in range(2):
            try:
                status, answer = await asyncio.wrap_future(
                    sensitivity_worker().submit(service.sensitivity_answer, body.get("design"), rule))
                break
            except BrokenProcessPool:
                workers.clear()         # the worker died (killed, out of memory): once more with a new one
                if attempt:
                    raise
        return JSONResponse(answer, status_code=status)

    async def parse(request):
        body = await _body(request)
        return JSONResponse({"design": service.parse_design_text(body.get("text"))})

    async def toml(request):
        body = await _body(request)
        design = design_of(body.get("design"))
        text = await run_in_threadpool(service.toml_text, design, body["design"])
        name = service.safe_stem(design.name) + ".toml"
        return Response(text, media_type="application/toml",
                        headers={"Content-Disposition": f'attachment; filename="{name}"'})

    async def save(request):
        body = await _body(request)
        design = design_of(body.get("design"))
        target, overwrite = body.get("target"), body.get("overwrite", False) is True
        if target == "file":
            if file is None:
                raise DesignError("target", "the server was started without a design file; save to the output folder")
            path = file
        elif target == "out":
            if out is None:
                raise DesignError("target", "the server was started without --out; download the file instead")
            out.mkdir(parents=True, exist_ok=True)
            path = out / f"{service.safe_stem(design.name)}.toml"
        else:
            raise DesignError("target", f"must be \"file\" or \"out\", got {target!r}")
        if path.exists() and not overwrite:
            return JSONResponse({"exists": str(path)}, status_code=409)
        text = await run_in_threadpool(service.toml_text, design, body["design"])
        path.write_text(text, encoding="utf-8")
        return JSONResponse({"path": str(path)})

    async def job_start(request):
        body = await _body(request)
        design = design_of(body.get("design"))
        job = await run_in_threadpool(jobs.start, body.get("kind"), design, body["design"],
                                      body.get("method", "global"), body.get("max_evaluations", 400))
        return JSONResponse(job.status())

    async def job_status(request):
        job_id = request.path_params["job_id"]
        if request.method == "DELETE":
            return JSONResponse(await run_in_threadpool(jobs.cancel, job_id))
        return JSONResponse(await run_in_threadpool(lambda: jobs.get(job_id).status()))

    async def job_file(request):
        job = jobs.get(request.path_params["job_id"])
        if job.state != "done":
            raise DesignError("job", f"the job is {job.state}, it has no result")
        path, name, media = job.artefact()
        return FileResponse(path, media_type=media, filename=name)

    async def job_save(request):
        job = jobs.get(request.path_params["job_id"])
        if job.state != "done":
            raise DesignError("job", f"the job is {job.state}, it has no result")
        if out is None:
            raise DesignError("target", "the server was started without --out; download the file instead")
        path, name, _media = job.artefact()
        out.mkdir(parents=True, exist_ok=True)
        target = _unique(out, Path(name).stem, Path(name).suffix)
        shutil.copyfile(path, target)
        return JSONResponse({"path": str(target)})

    async def user_error(request, exc):
        if isinstance(exc, BadRequest):
            return _error(400, str(exc))
        if isinstance(exc, (DesignError, GeometryError)):
            return JSONResponse(service.error_view(exc), status_code=422)
        if isinstance(exc, OSError):
            return _error(500, f"{exc.strerror or exc}: {exc.filename or ''}".rstrip(": "))
        print(f"strainwave serve: internal error on {request.url.path}: {exc!r}", file=sys.stderr)
        return _error(500, f"internal error: {type(exc).__name__}: {exc}")

    routes = [
        Route("/", index),
        Route("/api/schema", schema),
        Route("/api/evaluate", evaluate, methods=["POST"]),
        Route("/api/sensitivity", sensitivity, methods=["POST"]),
        Route("/api/parse", parse, methods=["POST"]),
        Route("/api/toml", toml, methods=["POST"]),
        Route("/api/save", save, methods=["POST"]),
        Route("/api/jobs", job_start, methods=["POST"]),
        Route("/api/jobs/{job_id}", job_status, methods=["GET", "DELETE"]),
        Route("/api/jobs/{job_id}/file", job_file),
        Route("/api/jobs/{job_id}/save", job_save, methods=["POST"]),
        Mount("/static", StaticFiles(directory=STATIC), name="static"),
    ]
    async def http_error(request, exc):
        return _error(exc.status_code, exc.detail or "error")

    @contextlib.asynccontextmanager
    async def lifespan(app):
        yield
        jobs.close()
        for worker in workers:
            worker.shutdown(cancel_futures=True)

    handlers = {exc: user_error for exc in (BadRequest, DesignError, GeometryError, OSError, Exception)}
    handlers[HTTPException] = http_error
    app = Starlette(routes=routes, exception_handlers=handlers, lifespan=lifespan)
    app.state.jobs = jobs
    return app
