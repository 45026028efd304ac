"""The course machinery: outline, check helpers for test cells, notebook lint, build, grading, CLI.

from course import checks as ck      # in notebook test cells
python -m course build | grade | ...  # see course/cli.py and course/README.md
"""

__version__ = "0.1.0"
