"""Speed of the course machinery (`python -m bench course`): nbgrader's fixed cost, one autograde, the build.

Each row is the median of a few runs of a multi-second operation, in temporary course folders; targets from
issue 4: an nbgrader command under 2 s, one student's autograde of one fixture-sized assignment under 6 s, the
whole course's build (lint, generate, leak check; notebook execution is the tests' job) under 60 s.
"""

from __future__ import annotations

import shutil
import statistics
import tempfile
import time
from pathlib import Path

from course import build as bld
from course import grade as grd
from course import notebooks as nbu
from course.outline import from_file

from ._timing import Row

FIXTURE = bld.REPO_ROOT / "tests" / "fixtures" / "course"
AID = "00_fixture"


def _median(f, repeats: int = 3) -> float:
    samples = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        samples.append(time.perf_counter() - t0)
    return statistics.median(samples)


def _check(proc) -> None:
    if proc.returncode != 0:
        raise RuntimeError(proc.stdout[-1500:] + proc.stderr[-1500:])


def run() -> list[Row]:
    outline = from_file(FIXTURE / "outline.py")
    rows = []
    with tempfile.TemporaryDirectory(prefix="bench-course-") as tmp:
        course = grd.new_course(Path(tmp) / "course", FIXTURE, [AID])
        grd.prepare_gradebook(course, [AID], outline)

        # The cost every nbgrader command pays before doing anything: imports, config, gradebook.
        rows.append(
            Row(
                "nbgrader fixed cost (db student list, config + gradebook)",
                _median(lambda: _check(grd.nbgrader(course, "db", "student", "list")), 5),
                limit_s=2.0,
            )
        )

        release = Path(tmp) / "release"
        bld.generate(course, [AID], release)
        folder = course / "submitted" / "bench_student" / AID
        folder.mkdir(parents=True)
        nbu.write(
            nbu.solution_submission(
                nbu.read(bld.notebook_path(release, "release", AID)),
                nbu.read(bld.notebook_path(course, "source", AID)),
            ),
            folder / f"{AID}.ipynb",
        )
        rows.append(
            Row(
                "autograde: one student, one assignment (fixture)",
                _median(lambda: _check(grd.nbgrader(course, "autograde", AID, "--force"))),
                limit_s=6.0,
            )
        )

        ids = bld.discover(bld.REPO_ROOT)
        quiet = lambda s: None  # noqa: E731
        rows.append(
            Row(
                f"build the whole course --check ({len(ids)} in source/)",
                _median(lambda: bld.build(bld.REPO_ROOT, check=True, out=quiet)),
                limit_s=60.0,
            )
        )
        copy = Path(tmp) / "fixture_copy"
        shutil.copytree(FIXTURE, copy)
        rows.append(
            Row(
                "build one assignment: lint, generate, leak check",
                _median(lambda: bld.build(copy, outline=outline, out=quiet)),
            )
        )
    return rows
