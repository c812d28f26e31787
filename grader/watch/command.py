"""The watch verb's work: one warm worker, a re-grade per save, the table, FILE and DIR rewritten.

Order after a save, cheapest first, so the student's editor hears back soonest: the saved
assignment is graded (the others keep their last result), ``--json FILE`` is rewritten, then the
report (only the panels whose pixels changed are drawn and encoded) and the live page's generation,
then the table is redrawn.
The worker is started and warmed once; a crash or a timeout kills it (grader/sandbox.py),
and a fresh one is started and warmed straight after the result is shown, not at the next
save. On Ctrl-C (or SIGTERM, SIGHUP) the worker is killed and the report server stopped;
the worker ignores SIGINT itself, so an interrupt never shows up as a crashed shader.
"""

from __future__ import annotations

import signal
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

from ..atomic import write_json
from ..errors import report_internal_error
from ..result import Message, Status
from ..jobs import warm
from ..runner import Options, grade_entries, new_result
from ..sandbox import Worker
from ..course.yamlcheck import SceneError
from ..submission import SHADER_FILES, SubmissionError, locate
from ..terminal import print_table

if TYPE_CHECKING:
    from .live import LiveReport

EXIT_STOPPED, EXIT_UNUSABLE = 0, 2
STEP_MS = 10  # quiet time after a change before grading: an editor's write-and-rename is one save (docs/performance.md)
IDLE_MS = 200  # the watcher's wake-up when nothing changes (the first one starts the grading)
RECYCLE_AFTER_RUNS = 200  # contexts and JIT caches leak a little: a fresh worker, between saves
CLEAR = "\033[H\033[2J"


class Unusable(Exception):
    """Nothing can be graded at all (no OpenGL context): the watch cannot go on."""


def shader_filter(names=SHADER_FILES):
    """A watch filter: only the shader files (of these ``names``: the course's assignments' files) matter;
    the JSON, the report or an editor's swap file never re-grade."""
    names = frozenset(names)

    def wanted(change, path: str) -> bool:
        return Path(path).name in names
    return wanted


class WatchSession:
    def __init__(self, path: Path, only: str | None, options: Options, json_target: str | None,
                 report_dir: str | None, out=None):
        self.path, self.only, self.options = path, only, options
        self.json_target, self.report_dir = json_target, report_dir
        self.out = out or sys.stdout
        self.course = options.course  # its verdicts' view (check.command.view_of) and its report's scenes
        self.names = self.course.names()
        self.files = set(SHADER_FILES)  # the files a save of which re-grades (check_path: the course's)
        # recycled by the Worker itself (sandbox.Worker.prepare), warmed with the submitted assignments
        self.worker = Worker(recycle_after=RECYCLE_AFTER_RUNS)
        self.document = new_result()
        self.images: dict = {}  # assignment -> scene -> SceneImages, for the report
        self.runs = 0
        self.live: LiveReport | None = None
        self.panels = None  # grader.report.PanelStore once there is a report: what is already on disk
        self.view = None  # as --view is read by grader check: the bundle's default

    # --- the loop's steps -----------------------------------------------------------------------

    def check_path(self) -> None:
        """PATH holds something to grade, and the report folder can be served. Raises SubmissionError (or
        SceneError: an assignment file that cannot be read)."""
        locate(self.path, self.names, self.only, files=self.course.shader_files)
        # each watched assignment's two files (its files:): a save of one of them re-grades
        self.files = {f for n in ([self.only] if self.only else self.names) for f in self.course.shader_files(n)}
        if self.report_dir:
            from .live import LiveReport

            Path(self.report_dir).mkdir(parents=True, exist_ok=True)
            self.live = LiveReport(Path(self.report_dir))

    def start(self) -> None:
        """Start and warm the worker, grade everything once (the watcher already listens). Raises Unusable."""
        try:
            entries = locate(self.path, self.names, self.only, files=self.course.shader_files)
        except SubmissionError:
            entries = []  # gone since check_path: grade() says so
        self._warm_with([e.assignment for e in entries])
        failed = self.worker.prepare()
        if failed is not None:
            raise Unusable(failed.detail)
        self.grade(None, [])

    def _warm_with(self, assignments) -> None:
        """What a fresh worker loads before its first job: these assignments' meshes, references, hints."""
        self.worker.warm_up = (warm, {"course": self.course, "assignments": list(assignments),
                                                    "hints": True})

    def assignments_of(self, changes) -> set | None:
        """The assignments whose files changed; None (all) when a change is outside every known folder."""
        try:
            entries = locate(self.path, self.names, self.only, files=self.course.shader_files)
        except SubmissionError:
            return None
        folders = {e.folder.resolve(): e.assignment for e in entries}
        found = set()
        for _, p in changes:
            name = folders.get(Path(p).resolve().parent)
            if name is None:
                return None  # a new assignment folder, a moved one: grade what is there now
            found.add(name)
        return found

    def grade(self, which: set | None, changed: list[str]) -> None:
        t0 = time.perf_counter()
        self.runs += 1
        try:
            entries = locate(self.path, self.names, self.only, files=self.course.shader_files)
        except SubmissionError as exc:
            self.document = new_result(self.document.renderer)
            self.document.errors = [Message.error(str(exc))]
            self.document.watch = {"run": self.runs, "changed": changed}
            self._publish(time.perf_counter() - t0, error=str(exc))
            return
        todo = [e for e in entries if which is None or e.assignment in which]
        fresh = new_result(self.document.renderer)
        graded = grade_entries(self.worker, todo, self.options, fresh)
        if graded.unavailable:
            raise Unusable(graded.unavailable)
        by_name = {a.name: a for a in self.document.assignments}
        by_name.update({a.name: a for a in fresh.assignments})
        for e in todo:  # a re-graded assignment shows its new images or none (a compile error), never old ones
            self.images.pop(e.assignment, None)
        self.images.update(graded.images)
        present = [e.assignment for e in entries]  # a folder removed since: its result goes too
        self.document = new_result(fresh.renderer or self.document.renderer)
        self.document.assignments = [by_name[n] for n in present if n in by_name]
        self.document.watch = {"run": self.runs, "changed": changed, "graded": [e.assignment for e in todo]}
        self._warm_with(present)
        self.images = {n: v for n, v in self.images.items() if n in present}
        self._publish(time.perf_counter() - t0)
        self._after(graded)

    def _publish(self, seconds: float, error: str = "") -> None:
        from ..check.command import exit_status, student_view, view_of

        document = self.document
        shown = student_view(document) if view_of(self) == "student" else document
        if self.json_target:  # first: the target is "save -> FILE rewritten"
            try:
                write_json(shown.to_json(), self.json_target)
            except OSError as exc:
                error = error or f"cannot write {self.json_target}: {exc.strerror}"
        report = None
        if self.report_dir:
            report = self._write_report()
        if hasattr(self.out, "isatty") and self.out.isatty():  # a terminal: redraw in place
            self.out.write(CLEAR)
        else:
            print(f"--- run {self.runs} ({time.strftime('%H:%M:%S')})", file=self.out)
        if error:
            print(f"grader: {error}", file=self.out)
        if shown.assignments:
            print_table(shown, self.out, report=self.live.url if self.live else report, submission=self.path)
        status = status_words(shown) if exit_status(shown) == 1 else \
            {0: "all passed", 2: "nothing graded"}[exit_status(shown)]
        changed = ", ".join((document.watch or {}).get("changed") or []) or "start"
        print(f"\nrun {self.runs} ({changed}): {status}, graded in {seconds:.2f} s; "
              f"watching {self.path} for saves (Ctrl-C to stop)", file=self.out, flush=True)

    def _write_report(self):
        from ..report import PanelStore, ReportError, write_report

        if self.panels is None:
            self.panels = PanelStore()
        try:
            index = write_report(Path(self.report_dir), self.document, self.course, self.images,
                                 submission=self.path, store=self.panels)
        except ReportError as exc:
            print(f"grader: {exc}", file=sys.stderr)
            return None
        if self.live is not None:
            self.live.publish(index, self.runs)
        return index

    def _after(self, graded) -> None:
        """A crashed or timed-out worker is replaced now, so the next save is graded warm."""
        broken = [f"{a.name} {a.status.words}" for a in graded.result.assignments
                  if a.status in (Status.CRASHED, Status.TIMED_OUT)]
        if broken:
            self.worker.kill()
        failed = self.worker.prepare()  # dead or due for recycling: a fresh, warm one now, not at the next save
        if broken:
            ready = "a fresh one is ready" if failed is None and self.worker.alive() else \
                "the next save starts a fresh one"
            print(f"grader: the grading worker was stopped ({', '.join(broken)}); {ready}", file=self.out,
                  flush=True)

    def close(self) -> None:
        self.worker.close()
        if self.live is not None:
            self.live.close()


def status_words(result) -> str:
    """What the status line says of a run where not everything passed, in the statuses' own words: one
    assignment's status ("compile error", "failed", "timed out", ...), or with several how many passed and
    what each of the others is ("1 of 3 passed; phong: compile error, cel: failed")."""
    assignments = result.assignments
    if len(assignments) == 1:
        return assignments[0].status.words
    others = [a for a in assignments if not a.passed]
    passed = len(assignments) - len(others)
    return f"{passed} of {len(assignments)} passed; " + ", ".join(f"{a.name}: {a.status.words}" for a in others)


def _interrupt(signum, frame):
    raise KeyboardInterrupt


def run(args) -> int:
    import watchfiles

    options = Options(args.course, keep_images=bool(args.report))
    if args.timeout:
        options.timeout = args.timeout
    path = Path(args.path)
    if path.is_symlink() and path.is_dir():
        path = path.resolve()  # as in grader check: the folder named on the command line is the user's choice
    signal.signal(signal.SIGTERM, _interrupt)
    if hasattr(signal, "SIGHUP"):  # Windows has none
        signal.signal(signal.SIGHUP, _interrupt)
    session = WatchSession(path, args.assignment, options, args.json, args.report)
    try:
        try:
            session.check_path()
        except (SubmissionError, SceneError, OSError) as exc:
            print(f"grader: {exc}", file=sys.stderr)
            return EXIT_UNUSABLE
        started = False
        # the first (empty) yield comes once the watcher listens: grading starts then, so a save made
        # while the worker warms up or the first grade runs is not missed
        for changes in watchfiles.watch(path, watch_filter=shader_filter(session.files), step=STEP_MS, debounce=1600,
                                        rust_timeout=IDLE_MS, yield_on_timeout=True, raise_interrupt=True):
            try:
                if not started:
                    started = True
                    session.start()
                elif changes:
                    session.grade(session.assignments_of(changes), sorted({_label(path, p) for _, p in changes}))
            except Unusable as exc:
                print(f"grader: {exc}", file=sys.stderr)
                return EXIT_UNUSABLE
            except Exception:  # the grader's own failure on this save: said in one line; the next save is graded
                report_internal_error("grader watch, grading a save")
                session.worker.kill()  # whatever state it was in, the next save starts a fresh one
    except KeyboardInterrupt:
        pass
    finally:
        signal.signal(signal.SIGINT, signal.SIG_IGN)  # a second Ctrl-C must not cut the clean-up short
        session.close()
        signal.signal(signal.SIGINT, signal.default_int_handler)
    print("grader watch: stopped", file=sys.stderr)
    return EXIT_STOPPED


def _label(root: Path, p: str) -> str:
    try:
        return Path(p).resolve().relative_to(root.resolve()).as_posix()
    except ValueError:
        return Path(p).name
