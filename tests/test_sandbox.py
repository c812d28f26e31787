"""A worker job is a module-level function, sent to the worker by its import path (grader/sandbox.py)."""

from __future__ import annotations

import sys
import types

import pytest

from grader import jobs
from grader.sandbox import Worker, job_name


def test_a_job_is_a_module_level_function_not_its_name():
    assert job_name(jobs.grade) == "grader.jobs.grade"

    def nested(state, progress):
        return None

    w = Worker()
    for wrong in ("grader.jobs.grade", lambda state, progress: None, nested, 3):
        with pytest.raises(TypeError, match="defined at a module's top level"):
            w.call(wrong)
    assert w.pid is None  # refused before any worker was started


def test_a_job_the_worker_cannot_import_is_that_jobs_error(worker, monkeypatch):
    """The parent pickles a job by reference; a module the worker cannot import fails that job (status error),
    not the worker, which runs the next job."""
    only_here = types.ModuleType("grader_test_only_in_the_parent")
    exec("def job(state, progress):\n    return 1\n", only_here.__dict__)
    monkeypatch.setitem(sys.modules, only_here.__name__, only_here)
    result = worker.call(only_here.job, timeout=60)
    assert result.status == "error" and "could not be loaded" in result.detail, result
    after = worker.call(jobs.renderer_info, timeout=60)
    assert after.status == "ok" and isinstance(after.value, str) and after.value
