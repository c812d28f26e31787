"""Isolation: every student program is built and rendered in a child process we can kill.

Measured on this project's machine (docs/security.md): a 40-level macro bomb hangs Mesa's preprocessor for over a
minute, a 100,000-term expression segfaults the process, and glcontext creates no robust
context, so a hang or crash cannot be caught inside the process. A :class:`Worker` is a
child started with ``spawn`` (fork after a GL context exists hangs, moderngl#414) that
holds one GL context across jobs, under an address-space limit, and is killed from
outside when a job overruns its wall-clock timeout. Its parent never creates a context.

A job is a module-level function ``f(state, progress, **kwargs)``, run in the worker:
``worker.call(jobs.grade, ...)`` sends the function itself, which pickles by its import path
(module and qualified name), so the worker imports the job's module and the parent has imported
it too (a job module opens no GL context when imported: grader.gl opens one on first use; a job of
a module run as ``python -m grader.robustness`` goes as ``__main__``'s, which multiprocessing runs in
the worker too, as ``__mp_main__``, and maps back in the parent). It
returns its own typed result (a dataclass or a NamedTuple: ``JobResult.value``, ``JobResult[T]``
for a job returning T). ``state`` is the worker's :class:`grader.workerstate.WorkerState` (its
renderer and what it keeps between jobs, each a named field), ``progress(text)`` says
what the job is doing (so a crash can be reported as "the shader compiler crashed" or
"crashed while rendering scene X"). ``progress(text, limit=S)`` also gives that stage its own
wall-clock limit (until the next note; grader.jobs.SceneWatch sets each scene's render this way), and
``progress(text, data=D)`` hands the parent a result as it is made (``JobResult.events``), so
what a job finished survives a kill.
"""

from __future__ import annotations

import multiprocessing
import os
import pickle
import shutil
import signal
import tempfile
import time
import traceback
import weakref
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Callable, Generic, TypeVar

if TYPE_CHECKING:
    from .workerstate import WorkerState
    from multiprocessing.connection import Connection
    from multiprocessing.process import BaseProcess

DEFAULT_TIMEOUT_S = 30.0  # per assignment; PrairieLearn's default for a whole job is 30 s
# address space, not resident memory: a worker peaks at 0.96 GB of mappings with 2 llvmpipe threads
# and 2.1 GB with 32 (Mesa's maximum); 4 GB leaves room for large framebuffers (docs/security.md)
DEFAULT_MEMORY_LIMIT_MB = 4096
DEFAULT_RECYCLE_AFTER = 40  # jobs per worker: contexts and JIT caches leak a little
STARTUP_TIMEOUT_S = 120.0


T = TypeVar("T")
Job = Callable[..., T]  # f(state, progress, **kwargs) -> T, defined at a module's top level


@dataclass
class JobResult(Generic[T]):
    status: str  # ok | crashed | timed_out | error | unavailable
    value: T | None = None  # what the job returned (status ok): its own typed result
    detail: str = ""
    stage: str = ""  # the last progress note before the end
    seconds: float = 0.0
    events: list = field(default_factory=list)  # progress(data=...) payloads, in order, kept after a kill
    stage_limit: float | None = None  # timed_out: the stage's own limit that ran out (None: the job's)
    traceback: str = ""  # error: the worker's traceback, for a log (never shown to a user)
    reported: bool = False  # error: a grader.errors.ReportedError, whose detail is the whole story


def _limit_resources(memory_limit_mb: int) -> None:
    try:
        import resource

        if memory_limit_mb:
            limit = memory_limit_mb * 1024 * 1024
            resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))  # no core files from a crashing driver
    except (ImportError, ValueError, OSError):
        pass
    try:  # die with the parent, even after kill -9 of the parent (Linux)
        import ctypes

        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except Exception:
        pass


def _tune_allocator() -> None:
    """Keep freed arrays in the heap (glibc) instead of unmapping each one.

    glibc serves every allocation of more than 128 KB to 32 MB with a fresh mmap and
    unmaps it on free, so each comparison's multi-megabyte float64 buffers are faulted
    in anew, page by page: that doubled the SSIM window's time (4.3-5.5 ms against 2.3 ms
    for a 200x211 crop, docs/performance.md). Freed memory is reused instead; the
    worker's footprint grows by at most the trim threshold. Blocks over 32 MB (frames and
    crops at 1024^2 and up) still get their own mapping: with 256 MB, the bench's 2048^2
    truth renders fragmented the heap past the 4 GB address-space limit.
    """
    try:
        import ctypes

        libc = ctypes.CDLL(None)
        libc.mallopt(-3, 32 << 20)  # M_MMAP_THRESHOLD (glibc's own dynamic ceiling): larger blocks are mapped
        libc.mallopt(-1, 64 << 20)  # M_TRIM_THRESHOLD: keep up to 64 MB free at the heap's top
    except (OSError, AttributeError, TypeError):  # not glibc (macOS: no mallopt; Windows: no CDLL(None))
        pass


def render_threads_for(jobs: int) -> int | None:
    """llvmpipe's rasteriser threads for one of ``jobs`` workers sharing this machine's cores.

    None (Mesa's default: one per core) for a single worker. With several, each gets its
    share, and a share of one core means no extra thread (LP_NUM_THREADS=0, rasterise in
    the calling thread): at 256x256 the hand-off costs more than the parallelism gives.
    Measured on 2 cores, 48 students: --jobs 2 took 7.7 s (median of 3) with 0 against
    8.0 s with two threads each; --jobs 1 took 12.9 s either way (docs/performance.md).
    """
    if jobs <= 1:
        return None
    try:
        cores = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        cores = os.cpu_count() or 1
    share = cores // jobs
    return 0 if share <= 1 else share


def _worker_main(conn, memory_limit_mb: int, quiet: bool, render_threads: int | None = None,
                 tmp: str | None = None) -> None:
    # Ctrl-C reaches the whole foreground process group: the parent decides (and kills us), so an
    # interrupt is never mistaken for a crashing shader
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if tmp is not None:  # the worker's own temporary folder: the parent removes it with the worker
        os.environ["TMPDIR"] = tempfile.tempdir = tmp
    _limit_resources(memory_limit_mb)
    _tune_allocator()
    if render_threads is not None:  # read by Mesa when the context opens; a user's own setting wins
        os.environ.setdefault("LP_NUM_THREADS", str(render_threads))
    if quiet:  # drivers print to fd 2 (Mesa warnings); keep the student's terminal clean
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, 1)
        os.dup2(devnull, 2)
    from .workerstate import WorkerState  # the worker's alone: the parent imports this module, and holds none

    state = WorkerState()
    conn.send(("ready", os.getpid()))

    def progress(text: str, limit: float | None = None, data=None) -> None:
        conn.send(("stage", text if limit is None and data is None else (text, limit, data)))

    while True:
        try:
            message = conn.recv_bytes()
        except (EOFError, OSError):
            return
        try:  # unpickled here, not by recv(): a job whose module cannot be imported is that job's error
            job = pickle.loads(message)
        except Exception as exc:
            conn.send(("error", (f"the job could not be loaded: {type(exc).__name__}: {exc}",
                                 traceback.format_exc(), False)))
            continue
        if job is None:
            return
        try:
            func, kwargs = job
            conn.send(("ok", func(state, progress, **kwargs)))
        except Exception as exc:
            from .glcontext import GLUnavailable

            from .errors import ReportedError

            if isinstance(exc, GLUnavailable):
                conn.send(("unavailable", str(exc)))
            elif isinstance(exc, ReportedError):  # a course's or a user's file: its message says it all
                conn.send(("error", (str(exc), "", True)))
            else:  # the grader's own failure: one line for the user, the traceback for a log
                conn.send(("error", ("".join(traceback.format_exception_only(type(exc), exc)).strip(),
                                     traceback.format_exc(), False)))


def describe_signal(exitcode: int | None) -> str:
    if exitcode is None:
        return "no exit code"
    if exitcode < 0:
        try:
            return f"signal {signal.Signals(-exitcode).name}"
        except ValueError:
            return f"signal {-exitcode}"
    return f"exit status {exitcode}"


class Worker:
    """One isolated worker process; ``call`` runs a job in it with a wall-clock timeout.

    The worker is replaced after ``recycle_after`` jobs (contexts and JIT caches leak a little)
    and whenever it died; a fresh one runs ``warm_up`` (a job and its kwargs) before the
    next job, outside that job's clock, so a cold start (imports, the GL context, meshes and
    references) never spends a student's time limit. Without ``warm_up`` it opens the GL context
    (:func:`open_renderer`).
    """

    def __init__(self, memory_limit_mb: int = DEFAULT_MEMORY_LIMIT_MB, recycle_after: int = DEFAULT_RECYCLE_AFTER,
                 quiet: bool | None = None, render_threads: int | None = None,
                 warm_up: tuple[Job[Any], dict[str, Any]] | None = None):
        self.memory_limit_mb = memory_limit_mb
        self.render_threads = render_threads  # see render_threads_for
        self.recycle_after = recycle_after
        self.warm_up: tuple[Job[Any], dict[str, Any]] = warm_up or (open_renderer, {})
        self.quiet = (not os.environ.get("GRADER_DEBUG")) if quiet is None else quiet
        self._process: BaseProcess | None = None
        self._conn: Connection | None = None
        self._tmp: str | None = None
        self._jobs = 0
        self.pid: int | None = None

    def start(self) -> None:
        # workers are the parallelism: one BLAS thread each (the SSIM window's GEMMs are small,
        # and two workers' spinning BLAS threads would share two cores); read by the child's numpy
        os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
        ctx = multiprocessing.get_context("spawn")
        parent, child = ctx.Pipe(duplex=True)
        # what the worker writes to temporary files (the portability check's sources) goes here, and
        # the folder goes with the worker: a worker killed mid-job (a timeout, a crash) leaks nothing
        self._tmp = tempfile.mkdtemp(prefix="grader-worker-")
        # removed by kill(), or at exit where a caller never closed this worker
        self._remove_tmp = weakref.finalize(self, shutil.rmtree, self._tmp, ignore_errors=True)
        self._process = ctx.Process(target=_worker_main, args=(child, self.memory_limit_mb, self.quiet,
                                                               self.render_threads, self._tmp),
                                    name="grader-worker", daemon=True)
        self._process.start()
        child.close()
        self._conn = parent
        self._jobs = 0
        if not parent.poll(STARTUP_TIMEOUT_S):
            self.kill()
            raise RuntimeError("the grading worker did not start")
        try:
            kind, self.pid = parent.recv()
        except (EOFError, OSError):
            code = self._process.exitcode
            self.kill()
            raise RuntimeError(f"the grading worker died at start ({describe_signal(code)})") from None

    def alive(self) -> bool:
        return self._process is not None and self._process.is_alive()

    def kill(self) -> None:
        p = self._process
        if p is not None:
            if p.is_alive():
                p.kill()
            p.join(5)
            try:
                p.close()
            except ValueError:
                pass
        if self._conn is not None:
            self._conn.close()
        if self._tmp is not None:
            self._remove_tmp()
        self._process = self._conn = self._tmp = None

    def close(self) -> None:
        if self.alive() and self._conn is not None and self._process is not None:
            try:
                self._conn.send(None)
                self._process.join(2)
            except (OSError, BrokenPipeError):
                pass
        self.kill()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def prepare(self) -> JobResult | None:
        """Start a fresh worker where there is none (or it is due for recycling) and warm it up;
        the warm-up's result when it could not open a GL context ('unavailable'), else None."""
        if self.alive() and self._jobs < self.recycle_after:
            return None
        self.kill()
        self.start()
        job, kwargs = self.warm_up
        result = self._run(job, STARTUP_TIMEOUT_S, kwargs)
        self._jobs = 0
        return result if result.status == "unavailable" else None  # other failures show in the next job

    def call(self, job: Job[T], timeout: float = DEFAULT_TIMEOUT_S, **kwargs) -> JobResult[T]:
        """Run ``job`` (a module-level function, not its name) in the worker under ``timeout``."""
        job_name(job)  # a lambda, a nested function or a string fails here, in the caller's words
        failed = self.prepare()
        if failed is not None:
            return failed
        return self._run(job, timeout, kwargs)

    def _run(self, job: Job[T], timeout: float, kwargs: dict) -> JobResult[T]:
        self._jobs += 1
        start = time.monotonic()
        stage = "starting"
        conn, process = self._conn, self._process
        assert conn is not None and process is not None  # prepare() started the worker
        try:
            conn.send((job, kwargs))
        except (OSError, BrokenPipeError):
            self.kill()
            return JobResult("crashed", detail="the worker was gone", stage=stage)
        deadline = start + timeout
        stage_deadline: float | None = None
        stage_limit: float | None = None
        events: list[Any] = []  # the jobs' progress data
        while True:
            now = time.monotonic()
            ends = deadline if stage_deadline is None else min(deadline, stage_deadline)
            left = ends - now
            if left <= 0 and not self._pending():  # a message that arrived in time still counts
                self.kill()
                fired = stage_limit if stage_deadline is not None and stage_deadline <= deadline else None
                overran = fired if fired is not None else timeout
                return JobResult("timed_out", detail=f"timed out after {overran:g} s", stage=stage,
                                 seconds=now - start, events=events, stage_limit=fired)
            try:
                ready = conn.poll(max(0.0, min(left, 0.5)))
            except (OSError, EOFError):
                ready = False
            if not ready:
                if not process.is_alive():
                    return self._crashed(stage, start, events)
                continue
            try:
                kind, payload = conn.recv()
            except (EOFError, OSError):
                return self._crashed(stage, start, events)
            if kind == "stage":
                limit, data = None, None
                if isinstance(payload, tuple):
                    payload, limit, data = payload
                stage = payload
                # each note ends the previous stage's own limit; a limit starts counting on arrival
                stage_deadline, stage_limit = (time.monotonic() + limit, limit) if limit is not None else (None, None)
                if data is not None:
                    events.append(data)
                continue
            seconds = time.monotonic() - start
            if kind == "ok":
                return JobResult("ok", payload, stage=stage, seconds=seconds, events=events)
            if kind == "unavailable":
                return JobResult("unavailable", detail=payload, stage=stage, seconds=seconds, events=events)
            detail, trace, reported = payload
            return JobResult("error", detail=detail, stage=stage, seconds=seconds, events=events, traceback=trace,
                             reported=reported)

    def _pending(self) -> bool:
        try:
            return self._conn is not None and bool(self._conn.poll(0))
        except (OSError, EOFError):
            return False

    def _crashed(self, stage: str, start: float, events=None) -> JobResult:
        process = self._process
        assert process is not None  # a job's worker: started, not yet killed
        process.join(5)
        code = process.exitcode
        self.kill()
        return JobResult("crashed", detail=describe_signal(code), stage=stage, seconds=time.monotonic() - start,
                         events=events or [])


def job_name(job: Job[Any]) -> str:
    """The import path a job is sent by (module.qualified_name); TypeError for what is not a module-level
    function, which could not be sent to the worker (pickle sends a function by that path)."""
    module, qualname = getattr(job, "__module__", None), getattr(job, "__qualname__", "")
    if isinstance(job, str) or not callable(job) or not module or not qualname or "<" in qualname:
        raise TypeError(f"a worker job is a function defined at a module's top level, not {job!r}")
    return f"{module}.{qualname}"


def open_renderer(state: WorkerState, progress) -> str:
    """The default warm-up: open the worker's GL context; the renderer's name."""
    return state.renderer.renderer


def run_inline(job: Job[T], **kwargs) -> T:
    """Run a job function in this process (tests and tools that need no isolation), with :func:`inline_state`."""
    job_name(job)
    return job(inline_state(), lambda text, limit=None, data=None: None, **kwargs)


_INLINE_STATE: WorkerState | None = None


def inline_state() -> WorkerState:
    """The state :func:`run_inline`'s jobs share in this process (created on first use)."""
    global _INLINE_STATE
    if _INLINE_STATE is None:
        from .workerstate import WorkerState

        _INLINE_STATE = WorkerState()
    return _INLINE_STATE
