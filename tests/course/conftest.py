"""Fixtures of the course-machinery tests.

Every test that takes `case` runs over the fixture assignment and over every assignment present in source/.
The expensive part, one nbgrader course with a batch of student submissions graded once, is the session
fixture `graded`, built in a temporary folder, never in the repository.
"""

from __future__ import annotations

import os
import shutil
import time
from dataclasses import dataclass
from pathlib import Path

import hostile
import pytest
from course_cases import (
    ALL_OUTLINE,
    CASES,
    CELL_TIMEOUT,
    FIXTURE_ROOT,
    FULL,
    REPO,
    Submission,
    case_id,
    fixture_submissions,
    generic_submissions,
    put,
    separate_cases,
    snapshot,
)

from course import build as bld
from course import grade as grd
from course import notebooks as nbu


def pytest_generate_tests(metafunc):
    if "case" in metafunc.fixturenames:
        metafunc.parametrize("case", CASES, ids=case_id)


HOSTILE_AIDS = ("00_fixture", "04_mass_matrix")  # the hostile corpus runs on these two assignments


@dataclass
class Graded:
    course: Path
    report: grd.Report
    expected: dict[tuple[str, str], Submission]
    seconds: float
    before: dict[str, bytes]  # the fixture course and the repository's grading folders, before grading


@pytest.fixture(scope="session")
def graded(tmp_path_factory) -> Graded:
    """One temporary course with every case's submissions, graded by one call of course.grade.grade."""
    before = snapshot()
    course = tmp_path_factory.mktemp("graded_course")
    shutil.copy2(REPO / bld.CONFIG_NAME, course / bld.CONFIG_NAME)
    expected = {}
    scratch = tmp_path_factory.mktemp("graded_release")
    for case in CASES:
        shutil.copytree(case.root / "source" / case.aid, course / "source" / case.aid)
    ids = [c.aid for c in CASES]
    bld.generate(course, ids, scratch)
    for case in CASES:
        release_nb = nbu.read(bld.notebook_path(scratch, "release", case.aid))
        full = case.root == FIXTURE_ROOT or FULL
        subs = generic_submissions(case, release_nb, full)
        if case.root == FIXTURE_ROOT:
            subs += separate_cases(case, release_nb) + fixture_submissions(case, release_nb)
        if case.aid in HOSTILE_AIDS:
            sol = nbu.solution_submission(release_nb, case.source_nb)
            subs += hostile.submissions(case, release_nb, sol, full=case.root == FIXTURE_ROOT or FULL)
        for sub in subs:
            put(course, case.aid, sub)
            expected[(sub.student, case.aid)] = sub
    t0 = time.perf_counter()
    report = grd.grade(
        course,
        ids,
        outline=ALL_OUTLINE,
        env={"COURSE_CELL_TIMEOUT": str(CELL_TIMEOUT), "COURSE_INTERRUPT_GRACE": "2"},
        out=lambda s: None,
    )
    return Graded(course, report, expected, time.perf_counter() - t0, before)


@pytest.fixture()
def kernel_env(monkeypatch):
    """Kernels started by the tests get the interpreter's bin/ on PATH, like nbgrader's."""
    monkeypatch.setenv("PATH", str(Path(os.sys.executable).parent) + os.pathsep + os.environ.get("PATH", ""))
