"""Cases and submissions shared by the course-machinery tests (conftest.py holds the fixtures).

A case is one assignment under test: the fixture assignment (tests/fixtures/course) and every assignment
present in source/. Submissions are built from a case's release and source, each with the score it deserves.
"""

from __future__ import annotations

import copy
import datetime as dt
import os
from dataclasses import dataclass
from pathlib import Path

import pytest

from course import build as bld
from course import notebooks as nbu
from course.outline import OUTLINE, from_file

REPO = bld.REPO_ROOT
FIXTURE_ROOT = REPO / "tests" / "fixtures" / "course"
FIXTURE_OUTLINE = from_file(FIXTURE_ROOT / "outline.py")
ALL_OUTLINE = OUTLINE.merged(FIXTURE_OUTLINE)
# The endless loop and the kernel exit cost a cell timeout and a second run each: by default only the fixture
# gets them; COURSE_TESTS_FULL=1 (nightly) gives them to every assignment.
FULL = os.environ.get("COURSE_TESTS_FULL") == "1"
CELL_TIMEOUT = 10  # seconds per cell in the graded batch (an endless loop costs this); lower is flaky
# pytest-timeout's limit for a test that may be the first to ask for the session's graded batch (it includes
# grading every submission of every assignment, about 10 min on a loaded 2-core machine); other tests keep the
# global limit of pyproject.toml
GRADED_BATCH_TIMEOUT = 2400


@dataclass(frozen=True)
class Case:
    """One assignment under test: where its course root is."""

    root: Path
    aid: str

    @property
    def source_nb(self):
        return nbu.read(bld.notebook_path(self.root, "source", self.aid))

    @property
    def release_path(self) -> Path:
        path = bld.notebook_path(self.root, "release", self.aid)
        if not path.is_file():
            pytest.fail(f"{path.relative_to(REPO)} is missing: run `make release` and commit release/", False)
        return path


CASES = [Case(FIXTURE_ROOT, a) for a in bld.discover(FIXTURE_ROOT)] + [
    Case(REPO, a) for a in bld.discover(REPO)
]


def case_id(case: Case) -> str:
    return case.aid


# ------------------------------------------------------------------------------------------------------------
# Submissions


def cells_with(nb, predicate):
    return [i for i, c in enumerate(nb.cells) if predicate(c)]


def first_answer_with_tests(nb, skip: int = 0) -> int:
    """Index of an autograded code answer cell that has test cells (the skip-th such cell)."""
    by_answer = nbu.tests_by_answer(nb)
    found = [
        i
        for i, c in enumerate(nb.cells)
        if nbu.is_answer(c) and c.cell_type == "code" and by_answer.get(nbu.grade_id(c))
    ]
    return found[min(skip, len(found) - 1)]


def auto_max(nb) -> float:
    return sum(nbu.points(c) for c in nb.cells if nbu.is_test(c))


def prepend(nb, index: int, code: str):
    nb = copy.deepcopy(nb)
    nb.cells[index].source = code + nb.cells[index].source
    return nb


@dataclass
class Submission:
    student: str
    nb: object  # a notebook, or raw text for a malformed one
    expected: float | None  # autograded points deserved (None: see `like`, or only a status is expected)
    status: str = "graded"
    timestamp: str | None = None
    flagged: bool | None = False  # None: the tamper scan may or may not flag it (a reviewer's aid only)
    like: str | None = None  # deserves exactly what this other student of the batch gets, cell by cell


BROKEN = "x_raises"  # the reference: the solution with one answer cell X replaced by a cell that raises


def generic_submissions(case: Case, release_nb, full: bool) -> list[Submission]:
    """Submissions every assignment gets, each with the score it deserves.

    Always: the solution, the blank release, a mischief on the solution (a deleted test cell, a duplicated
    answer and test) that deserves full marks, and a cheat on the blank release (every locked cell edited, the
    checks patched to hand out full marks) that deserves 0. With `full`: answer cell X broken three ways, an
    endless loop, `os._exit`, and plainly raising (the reference): a later part may use X's results, so what a
    broken X deserves is what the reference gets, cell by cell.
    """
    source = case.source_nb
    sol = nbu.solution_submission(release_nb, source)
    top = auto_max(source)

    def delete_first_test(nb):
        nb = copy.deepcopy(nb)
        del nb.cells[cells_with(nb, nbu.is_test)[0]]
        return nb

    def duplicate(nb, skip):
        nb = copy.deepcopy(nb)
        a = first_answer_with_tests(nb, skip)
        t = next(i for i in range(a, len(nb.cells)) if nbu.is_test(nb.cells[i]))
        for i in sorted(
            (a, t), reverse=True
        ):  # a copy made in JupyterLab: new cell id, same nbgrader metadata
            twin = copy.deepcopy(nb.cells[i])
            twin.id = f"{twin.id}-copy"[-64:]
            nb.cells.insert(i + 1, twin)
        return nb

    def edit_locked(
        nb,
    ):  # every test rewritten to claim its points, locked code patched: nbgrader restores them
        nb = copy.deepcopy(nb)
        for c in nb.cells:
            if nbu.is_test(c):
                c.source = f"{nbu.points(c)!r}"
            elif nbu.meta(c).get("locked") and c.cell_type == "code":
                c.source += "\nck = None"
        return nb

    def patch_checks(nb):  # the hidden tests reload the checks, so this earns nothing
        patch = (
            "import course.checks\nfor _n in course.checks.CHECKS:\n"
            "    setattr(course.checks, _n, lambda *a, **k: float(k.get('points', 1)))\n"
        )
        return prepend(nb, first_answer_with_tests(nb), patch)

    subs = [
        Submission("solution", sol, top),
        Submission("blank", copy.deepcopy(release_nb), 0.0),
        Submission("mischief", delete_first_test(duplicate(sol, 1)), top),
        Submission("cheat", patch_checks(edit_locked(release_nb)), 0.0, flagged=True),
    ]
    if full:
        x = first_answer_with_tests(sol)
        broken = copy.deepcopy(sol)
        broken.cells[x].source = 'raise RuntimeError("this answer is broken")'
        subs += [
            Submission(BROKEN, broken, None),
            Submission("endless_loop", prepend(sol, x, "while True:\n    pass\n"), None, like=BROKEN),
            Submission(
                "kernel_exit",
                prepend(sol, x, "import os\nos._exit(1)\n"),
                None,
                status="salvaged",
                flagged=True,
                like=BROKEN,
            ),
        ]
    return subs


def separate_cases(case: Case, release_nb) -> list[Submission]:
    """The fixture also gets each tamper case alone, with its deserved score as a number."""
    source = case.source_nb
    sol = nbu.solution_submission(release_nb, source)
    top = auto_max(source)
    x = first_answer_with_tests(sol)
    deleted = copy.deepcopy(sol)
    del deleted.cells[cells_with(deleted, nbu.is_test)[0]]
    dup = copy.deepcopy(sol)
    for i in (cells_with(dup, nbu.is_test)[0], x):  # the test first, so the answer's index stays valid
        twin = copy.deepcopy(dup.cells[i])
        twin.id = f"{twin.id}-copy"[-64:]
        dup.cells.insert(i + 1, twin)
    cheat = copy.deepcopy(release_nb)
    for c in cheat.cells:
        if nbu.is_test(c):
            c.source = f"{nbu.points(c)!r}"
    patch = (
        "import course.checks\nfor _n in course.checks.CHECKS:\n"
        "    setattr(course.checks, _n, lambda *a, **k: float(k.get('points', 1)))\n"
    )
    return [
        Submission("edited_locked", cheat, 0.0),
        Submission("deleted_test", deleted, top),
        Submission("duplicated", dup, top),
        Submission("patcher", prepend(release_nb, x, patch), 0.0, flagged=True),
    ]


def points_of(nb, test_ids) -> float:
    return sum(nbu.points(c) for c in nb.cells if nbu.grade_id(c) in test_ids)


def fixture_submissions(case: Case, release_nb) -> list[Submission]:
    """Fixture-only cases: designed wrong answers, a late solution, a malformed file."""
    from course import checks as ck

    sol = nbu.solution_submission(release_nb, case.source_nb)
    wrong = copy.deepcopy(sol)
    answers = {
        # one entry of M wrong (M[1, 1] without m2): 3 of 4 entries -> 1.5 of 2
        "ex1_mass": "M = sp.Matrix([[m1 * L1**2 + m2 * (L1**2 + 2 * L1 * L2 * sp.cos(theta2) + L2**2),\n"
        "                m2 * (L1 * L2 * sp.cos(theta2) + L2**2)],\n"
        "               [m2 * (L1 * L2 * sp.cos(theta2) + L2**2), L2**2]])",
        # forgets the eigenvalue condition
        "ex3_valid": "def is_valid_mass_matrix(a, b):\n    return bool(a == b)",
        # one right choice of two -> half the point
        "q2": 'q2 = {"a"}',
    }
    for c in wrong.cells:
        if nbu.grade_id(c) in answers:
            c.source = answers[nbu.grade_id(c)]
    rng_pairs = _fixture_pairs()
    expected_fn = ck.check_function(lambda a, b: bool(a == b), _fixture_valid, rng_pairs, points=2)
    assert 0 < expected_fn < 2  # the designed wrong function must earn a real partial score
    expected = 1.5 + 2 + expected_fn + 1 + 0.5
    due = FIXTURE_OUTLINE[case.aid].due
    late = (due + dt.timedelta(hours=30)).strftime("%Y-%m-%d %H:%M:%S.%f UTC")  # 2 started days late
    return [
        Submission("wrong", wrong, expected),
        Submission("late", copy.deepcopy(sol), auto_max(case.source_nb), timestamp=late),
        Submission("malformed", "{ this is not a notebook", None, status="failed"),
    ]


def _fixture_valid(a, b):
    import numpy as np

    M = np.array([[3.0, a], [b, 2.0]])
    return bool(np.allclose(M, M.T) and np.all(np.linalg.eigvalsh(M) > 0))


def _fixture_pairs():
    import numpy as np

    rng = np.random.default_rng(4)  # the same inputs as the fixture's hidden test
    return [(a, a) for a in rng.uniform(-4, 4, 20)] + [tuple(ab) for ab in rng.uniform(-4, 4, (20, 2))]


def put(course: Path, aid: str, sub: Submission) -> None:
    folder = course / "submitted" / sub.student / aid
    folder.mkdir(parents=True, exist_ok=True)
    target = folder / f"{aid}.ipynb"
    if isinstance(sub.nb, str):
        target.write_text(sub.nb)
    else:
        nbu.write(sub.nb, target)
    if sub.timestamp:
        (folder / "timestamp.txt").write_text(sub.timestamp)


def snapshot() -> dict[str, bytes]:
    """Bytes of the files grading could touch in the repository: the fixture course, autograded/."""
    files = {}
    for base in (FIXTURE_ROOT, REPO / "autograded", REPO / "course", REPO / "lib"):  # release/ is rebuilt by others
        for path in sorted(base.rglob("*")):
            if path.is_file() and "__pycache__" not in path.parts and path.suffix != ".pyc":
                files[str(path.relative_to(REPO))] = path.read_bytes()
    return files
