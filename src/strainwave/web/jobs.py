"""Slow work started from the page (optimise, report, exports, analyse), each as ``strainwave`` commands in
processes of their own (``analyse``: the drive as built, its summary and a zip of its JSON, CSV
and figures).

Processes, not threads, so that a slow optimisation never holds the server's interpreter while
other clients edit. A job's files live in a private temporary folder the browser never names (it
only knows the job's random id): the design it started from and what the commands wrote. Progress
is read from the commands' own progress lines on stderr: the optimiser's ``[count/budget time,
~left] ...`` and the report's ``figure i/n``. The commands are the command line's own, so the page's
report and exports are exactly what ``strainwave report`` and ``strainwave export`` write.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
import tempfile
import threading
import tomllib
import uuid
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

from strainwave.design.files import Design, load_design
from strainwave.errors import EXIT_NO_PASSING_DESIGN, EXIT_OK, DesignError
from strainwave.web.service import safe_stem, toml_text

#: Jobs that may run at once (each takes a core), counted over every page the server serves; more
#: wait in turn, first come first served ("queued, n ahead"), up to MAX_WAITING.
MAX_RUNNING = 2
MAX_WAITING = 4
#: Evaluation budgets the page may ask the global optimiser for.
BUDGET_RANGE = (20, 5000)
OPTIMISER_LINE = re.compile(r"^\[\s*(\d+)/(\d+)\s+([\d.]+) s(?:, ~(\d+) s left)?\]")
FIGURE_LINE = re.compile(r"figure (\d+)/(\d+)")
KINDS = ("optimise", "report", "exports", "analyse")
#: Jobs whose result is a zip of their output folder.
ZIPPED = ("exports", "analyse")


def _commands(kind: str, start: Path, out: Path, method: str, budget: int) -> list[list[str]]:
    if kind == "optimise":
        return [["optimise", str(start), "-o", str(out / "optimised.toml"), "--method", method,
                 "--max-evaluations", str(budget)]]
    if kind == "report":
        return [["report", str(start), "-o", str(out / "report.html")]]
    if kind == "analyse":
        return [["analyse", str(start), "--json", str(out / "analysis.json"), "--out", str(out / "as-built")]]
    return [["design", str(start), "--json", str(out / "figures.json"), "--out", str(out / "profiles")],
            ["export", str(start), "--format", "dxf", "--out", str(out / "drawings.dxf")],
            ["export", str(start), "--format", "svg", "--out", str(out / "svg")],
            ["export", str(start), "--format", "csv", "--out", str(out / "cmm")]]


class Queue:
    """The running slots and the jobs waiting for one, in the order they were started."""

    def __init__(self, slots: int):
        self.slots = slots
        self.running = 0
        self.waiting: list = []
        self.turn = threading.Condition()

    def ahead(self, job) -> int:
        """How many jobs will start before ``job`` (0: it takes the next free slot)."""
        with self.turn:
            return self.waiting.index(job) if job in self.waiting else 0

    def join(self, job) -> None:
        """Put ``job`` at the end of the line (before its thread starts: the line is the start order)."""
        with self.turn:
            self.waiting.append(job)

    def wait_turn(self, job) -> bool:
        """Block until ``job`` is first in line and a slot is free (True), or it is cancelled (False)."""
        with self.turn:
            while not job.cancelled and (self.running >= self.slots or self.waiting[0] is not job):
                self.turn.wait(0.2)
            self.waiting.remove(job)
            if not job.cancelled:
                self.running += 1
            self.turn.notify_all()
            return not job.cancelled

    def done(self) -> None:
        with self.turn:
            self.running -= 1
            self.turn.notify_all()


@dataclass
class Job:
    id: str
    kind: str
    name: str                       #: stem of the files handed back (the design's name, made safe)
    folder: Path
    commands: list
    budget: int = 0
    lines: list = field(default_factory=list)
    done_share: float = 0.0         #: 0..1
    process: subprocess.Popen | None = None
    state: str = "queued"           #: queued, running, done, failed, cancelled
    exit_code: int | None = None
    cancelled: bool = False
    thread: threading.Thread | None = None
    queue: Queue | None = None

    def run_in_turn(self) -> None:
        """Wait for this job's turn (or for a cancel meanwhile), then run."""
        if not self.queue.wait_turn(self):
            self.state = "cancelled"
            return
        try:
            self.state = "running"
            self.run()
        finally:
            self.queue.done()

    def run(self) -> None:
        out = self.folder / "out"
        for i, args in enumerate(self.commands):
            if self.cancelled:
                break
            step = f"step {i + 1}/{len(self.commands)}: " if len(self.commands) > 1 else ""
            self.lines.append(f"{step}strainwave {args[0]}"
                              + (f" --format {args[args.index('--format') + 1]}" if "--format" in args else ""))
            log = (self.folder / f"stdout-{i}.txt").open("w", encoding="utf-8")
            self.process = subprocess.Popen([sys.executable, "-m", "strainwave", *args], stdout=log,
                                            stderr=subprocess.PIPE, stdin=subprocess.DEVNULL, text=True,
                                            cwd=self.folder)
            log.close()
            for line in self.process.stderr:
                self._progress(line.rstrip("\n"), i)
            code = self.exit_code = self.process.wait()
            if self.cancelled:
                break
            # optimise exits EXIT_NO_PASSING_DESIGN when its best design still fails a check: a result
            # all the same, which the page shows with its failing checks.
            if code != EXIT_OK and not (self.kind == "optimise" and code == EXIT_NO_PASSING_DESIGN):
                self.state = "failed"
                return
            self.done_share = (i + 1) / len(self.commands)
        if self.cancelled:
            self.state = "cancelled"
            return
        if self.kind in ZIPPED:
            with zipfile.ZipFile(self.folder / f"{self.kind}.zip", "w", zipfile.ZIP_DEFLATED) as z:
                for path in sorted(out.rglob("*")):
                    if path.is_file():
                        z.write(path, f"{self.name}/{path.relative_to(out)}")
        self.state = "done"

    def _progress(self, line: str, step: int) -> None:
        if line[:1].isspace() and line.strip() and self.lines:
            # The optimiser wraps a progress line, indenting the rest: one line for the page.
            self.lines[-1] += " " + line.strip()
            return
        self.lines.append(line)
        del self.lines[:-200]
        m = OPTIMISER_LINE.match(line) or FIGURE_LINE.search(line)
        if m:
            share = int(m.group(1)) / max(int(m.group(2)), 1)
            self.done_share = (step + min(share, 1.0)) / len(self.commands)

    def artefact(self) -> tuple[Path, str, str]:
        """(file, download name, media type) of a finished job."""
        if self.kind == "report":
            return self.folder / "out" / "report.html", f"{self.name}-report.html", "text/html"
        if self.kind in ZIPPED:
            return self.folder / f"{self.kind}.zip", f"{self.name}-{self.kind}.zip", "application/zip"
        return self.folder / "out" / "optimised.toml", f"{self.name}-optimised.toml", "application/toml"

    def status(self) -> dict:
        out = {"id": self.id, "kind": self.kind, "state": self.state, "share": self.done_share,
               "last": self.lines[-1] if self.lines else ("" if self.state == "done" else "starting")}
        if self.state == "queued":
            ahead = out["ahead"] = self.queue.ahead(self) if self.queue is not None else 0
            if not self.lines:
                out["last"] = (f"waiting for a free slot{f' behind {ahead} job' + 's' * (ahead > 1) if ahead else ''}: "
                               f"{MAX_RUNNING} jobs run at once, shared by every page of this server")
        if self.state == "failed":
            out["error"] = self.lines[-1] if self.lines else "the command stopped without a result"
        if self.state == "done" and self.kind in ("optimise", "analyse"):
            out["summary"] = (self.folder / "stdout-0.txt").read_text(encoding="utf-8", errors="replace")
        if self.state == "done" and self.kind == "optimise":
            path = self.artefact()[0]
            load_design(path)
            out["design"] = tomllib.loads(path.read_text(encoding="utf-8"))
            out["passed"] = self.exit_code == EXIT_OK
        return out


class Jobs:
    """The server's jobs, by id (uuid4 hex: nothing a client can guess or turn into a path)."""

    def __init__(self):
        self._jobs: dict[str, Job] = {}
        self._lock = threading.Lock()
        self._queue = Queue(MAX_RUNNING)

    def start(self, kind, design: Design, data: dict, method="global", budget=400) -> Job:
        """Start ``kind`` on ``design`` (validated from the page's design dict ``data``)."""
        if kind not in KINDS:
            raise DesignError("kind", f"must be one of {', '.join(KINDS)}, got {kind!r}")
        if kind == "optimise":
            if method not in ("global", "paper"):
                raise DesignError("method", f"must be \"global\" or \"paper\", got {method!r}")
            if (isinstance(budget, bool) or not isinstance(budget, int)
                    or not BUDGET_RANGE[0] <= budget <= BUDGET_RANGE[1]):
                raise DesignError("max_evaluations",
                                  f"must be an integer in {BUDGET_RANGE[0]}-{BUDGET_RANGE[1]}, got {budget!r}")
        with self._lock:
            unfinished = sum(j.state in ("queued", "running") for j in self._jobs.values())
            if unfinished >= MAX_RUNNING + MAX_WAITING:
                raise DesignError("", f"{MAX_RUNNING} jobs are running and {unfinished - MAX_RUNNING} waiting; "
                                      "wait for one or cancel it")
            folder = Path(tempfile.mkdtemp(prefix=f"strainwave-{kind}-"))
            start = folder / "start.toml"
            start.write_text(toml_text(design, data), encoding="utf-8")
            (folder / "out").mkdir()
            job = Job(uuid.uuid4().hex, kind, safe_stem(design.name), folder,
                      _commands(kind, start, folder / "out", method, budget if isinstance(budget, int) else 0),
                      budget if kind == "optimise" else 0, queue=self._queue)
            self._queue.join(job)
            job.thread = threading.Thread(target=job.run_in_turn, daemon=True)
            job.thread.start()
            self._jobs[job.id] = job
            return job

    def get(self, job_id) -> Job:
        job = self._jobs.get(job_id) if isinstance(job_id, str) else None
        if job is None:
            raise DesignError("job", "no such job")
        return job

    def cancel(self, job_id) -> dict:
        job = self.get(job_id)
        job.cancelled = True
        if job.process is not None and job.process.poll() is None:
            job.process.terminate()
        if job.thread is not None:
            job.thread.join(timeout=10)
        return job.status()

    def close(self) -> None:
        """Stop every job and remove its folder (the server is shutting down)."""
        for job in list(self._jobs.values()):
            if job.state in ("queued", "running"):
                self.cancel(job.id)
            shutil.rmtree(job.folder, ignore_errors=True)
        self._jobs.clear()
