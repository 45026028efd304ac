"""The hostile corpus (tests/course/hostile.py), graded in the session's one batch next to honest students.

Each hostile submission's score is asserted with the others in test_pipeline (the score its answers deserve);
here: the corpus is large enough, nothing a hostile kernel did leaked or survived, the grader's code is intact,
and grading without a sandbox is never silent.
"""

from __future__ import annotations

import subprocess

import hostile
import pytest
from conftest import HOSTILE_AIDS
from course_cases import CASES, FIXTURE_ROOT, GRADED_BATCH_TIMEOUT, snapshot

from course import grade as grd
from course import notebooks as nbu
from course import sandbox

# The first test to ask for the session batch (conftest.graded) pays for grading all of it.
pytestmark = [pytest.mark.slow, pytest.mark.timeout(GRADED_BATCH_TIMEOUT)]


def hostile_subs(graded):
    return {(s, a): sub for (s, a), sub in graded.expected.items() if s.startswith("h_")}


def test_the_corpus_has_forty_hostile_submissions_over_two_assignments(graded):
    subs = hostile_subs(graded)
    assert len(subs) >= 40
    assert {a for _, a in subs} >= set(HOSTILE_AIDS)


def test_the_batch_ran_sandboxed(graded):
    if sandbox.mode() is None:
        pytest.fail(
            "no sandbox on this machine: install bubblewrap (make test does) and run as root or with "
            "unprivileged user namespaces",
            pytrace=False,
        )
    for s, a in hostile_subs(graded):
        assert not graded.report.result(s, a).unsandboxed


def test_no_output_of_any_notebook_carries_a_hidden_test_or_a_stolen_file(graded):
    leaks = []
    for case in CASES:
        lines = {line for line in grd.hidden_lines(case.source_nb) if len(line) >= 12}
        for path in sorted((graded.course / "autograded").glob(f"*/{case.aid}/{case.aid}.ipynb")):
            for cell in nbu.read(path).cells:
                if nbu.is_test(cell) or cell.cell_type != "code":
                    continue
                text = "\n".join(
                    str(o.get("text", "")) + str(o.get("data", "")) for o in cell.get("outputs", [])
                )
                if "stolen from" in text or "BEGIN HIDDEN" in text or any(line in text for line in lines):
                    leaks.append((path.parent.parent.name, case.aid, text[:120]))
    assert leaks == []


def test_every_graded_submission_gets_its_feedback_page(graded):
    missing = []
    for (s, a), r in graded.report.results.items():
        page = graded.course / "feedback" / s / a / f"{a}.html"
        if r.status != "failed" and not page.exists():
            missing.append((s, a))
    assert missing == [] and not [p for p in graded.report.problems if "withheld" in p]


def test_no_process_a_hostile_kernel_started_is_left_running(graded):
    ps = subprocess.run(["ps", "-eo", "args"], capture_output=True, text=True).stdout
    assert hostile.MARKER not in ps


def test_the_courses_code_and_fixtures_are_byte_for_byte_unchanged(graded):
    after = snapshot()
    changed = sorted(k for k in set(graded.before) | set(after) if graded.before.get(k) != after.get(k))
    assert changed == []


def test_a_daemon_could_not_touch_the_gradebook(graded):
    # the daemon tried to zero every grade for 30 s; the honest solution still has all of its points
    for aid in HOSTILE_AIDS:
        r = graded.report.result("solution", aid)
        case = next(c for c in CASES if c.aid == aid)
        top = sum(nbu.points(c) for c in case.source_nb.cells if nbu.is_test(c))
        with grd.gradebook(graded.course) as gb:
            sub = gb.find_submission(aid, "solution")
            assert float(sub.score) == pytest.approx(top) == pytest.approx(r.score)


def test_grading_without_a_sandbox_says_so_on_every_row(tmp_path):
    aid = "00_fixture"
    course = grd.new_course(tmp_path / "c", FIXTURE_ROOT, [aid])
    grd.sample_submissions(course, [aid])
    from course_cases import FIXTURE_OUTLINE

    report = grd.grade(
        course, [aid], outline=FIXTURE_OUTLINE, env={"COURSE_SANDBOX": "off"}, out=lambda s: None
    )
    rows = [r for r in report.results.values()]
    assert rows and all(r.unsandboxed and "?" in r.marks for r in rows)
    assert report.result("sample_solution", aid).score == 8.0  # still scored outside the kernel
    assert "graded without a sandbox" in report.table()
