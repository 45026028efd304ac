"""Small helpers over nbgrader notebooks, shared by the build, the grader and the tests.

Cell roles (nbgrader metadata): an *answer* is a solution cell without points (autograded answer); a *test*
is a grade code cell that is not a solution; a *manual* cell is a solution cell with points (graded by hand).
"""

from __future__ import annotations

import copy
from pathlib import Path

import nbformat

SOLUTION = ("BEGIN SOLUTION", "END SOLUTION")
HIDDEN = ("BEGIN HIDDEN TESTS", "END HIDDEN TESTS")
MARK_SCHEME = ("BEGIN MARK SCHEME", "END MARK SCHEME")
DELIMITERS = (*SOLUTION, *HIDDEN, *MARK_SCHEME)


def read(path: str | Path):
    return nbformat.read(str(path), as_version=4)


def write(nb, path: str | Path) -> None:
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    nbformat.write(nb, str(path))


def meta(cell) -> dict:
    return cell.get("metadata", {}).get("nbgrader", {}) or {}


def grade_id(cell) -> str | None:
    return meta(cell).get("grade_id")


def is_answer(cell) -> bool:
    m = meta(cell)
    return bool(m.get("solution")) and not m.get("grade")


def is_test(cell) -> bool:
    m = meta(cell)
    return cell.get("cell_type") == "code" and bool(m.get("grade")) and not m.get("solution")


def is_manual(cell) -> bool:
    m = meta(cell)
    return bool(m.get("grade")) and bool(m.get("solution"))


def points(cell) -> float:
    return float(meta(cell).get("points", 0) or 0)


def split_regions(source: str, delimiters: tuple[str, str]) -> tuple[list[str], list[str]]:
    """(lines inside delimited regions, lines outside), no delimiter lines; an open region runs to the end."""
    inside, outside, inner = [], [], False
    begin, end = delimiters
    for line in source.split("\n"):
        if begin in line:
            inner = True
        elif end in line:
            inner = False
        else:
            (inside if inner else outside).append(line)
    return inside, outside


def without(source: str, delimiters: tuple[str, str]) -> str:
    return "\n".join(split_regions(source, delimiters)[1])


def tests_by_answer(nb) -> dict[str, list[str]]:
    """Answer grade id -> ids of its test cells (`X_test`, `X_test_...`), by the course's naming rule."""
    answers = [grade_id(c) for c in nb.cells if is_answer(c)]
    out: dict[str, list[str]] = {a: [] for a in answers}
    for c in nb.cells:
        if is_test(c):
            owner = answer_of(grade_id(c))
            if owner in out:
                out[owner].append(grade_id(c))
    return out


def answer_of(test_id: str | None) -> str | None:
    if not test_id:
        return None
    if test_id.endswith("_test"):
        return test_id[: -len("_test")]
    if "_test_" in test_id:
        return test_id.split("_test_")[0]
    return None


def solution_submission(release_nb, source_nb):
    """The release notebook with every answer and manual cell filled in from the source: what a perfect
    student hands in (their copy still carries the release's checksums and no hidden tests)."""
    nb = copy.deepcopy(release_nb)
    solved = {grade_id(c): c for c in source_nb.cells if meta(c).get("solution")}
    for cell in nb.cells:
        gid = grade_id(cell)
        if gid in solved:
            src = without(solved[gid].source, MARK_SCHEME)
            src = "\n".join(line for line in src.split("\n") if not any(d in line for d in SOLUTION))
            cell.source = src.strip("\n") if cell.cell_type == "markdown" else src
    return nb
