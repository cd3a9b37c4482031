"""scipy's own tests, unmodified and run from the installed scipy, against
rigidkit.scipy (issue 14 item 3).  See scipy_suite.py for how: a subprocess
runs pytest on scipy's installed scipy/spatial/transform/tests/*.py with the
scipy_suite plugin, which puts rigidkit.scipy's classes into
scipy.spatial.transform before collection.

Per file: at least 95 % of the in-scope tests that run pass, and every
failure is a documented deviation (rigidkit.scipy.DEVIATIONS).  A file whose
classes are not all in rigidkit.scipy yet is counted and reported, and its
test is skipped (scipy_suite.SUBSTITUTES is the one table to enable it).
The counts are printed in pytest's terminal summary (tests/conftest.py).
"""

from __future__ import annotations

import os
import re
from pathlib import Path

import pytest

import scipy_suite

scipy = pytest.importorskip("scipy")

@pytest.fixture(scope="module")
def suite(tmp_path_factory):
    lo, hi = scipy_suite.SCIPY_RANGE
    if not lo <= scipy_suite.scipy_version() < hi:
        pytest.skip(f"scipy {scipy.__version__} is outside the range the suite is known to pass with: {lo} to {hi}")
    per, outcomes, proc = scipy_suite.run_suite(tmp_path_factory.mktemp("scipy_suite") / "results.json")
    assert outcomes, f"scipy's tests did not run:\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}"
    scipy_suite.RESULTS.update(per)
    return per, outcomes


@pytest.mark.parametrize("file", list(scipy_suite.FILES))
def test_scipy_file(suite, file):
    per, outcomes = suite
    c = per[file]
    assert c["total"] > 0, f"no test of {file} ran"
    if not scipy_suite.enabled(file):
        pytest.skip("; ".join(scipy_suite.summary_lines({file: c})))
    ran = c["passed"] + c["failed"]
    why = {n: outcomes.get(n + "#why", "") for n in c["undocumented"]}
    assert not c["undocumented"], (
        f"{file}: failures neither fixed nor in rigidkit.scipy.DEVIATIONS:\n"
        + "\n".join(f"{n}: {w}" for n, w in why.items())
    )
    assert c["passed"] >= scipy_suite.PASS_RATE * ran, scipy_suite.summary_lines({file: c})


def test_out_of_scope_tests_exist():
    """Every out-of-scope entry names a test scipy's files still have (a
    renamed one would silently stop being excluded)."""
    tests = scipy_suite.scipy_tests_dir()
    for key in scipy_suite.OUT_OF_SCOPE:
        f, name = key.split("::")
        assert f"def {name}(" in (tests / f).read_text(), key


def test_deviations_name_tests():
    from rigidkit.scipy import DEVIATIONS

    tests = scipy_suite.scipy_tests_dir()
    for key, reason in DEVIATIONS.items():
        f, name = key.split("::")
        assert f in scipy_suite.FILES and f"def {name}(" in (tests / f).read_text(), key
        assert reason.strip(), key


DOC = Path(__file__).resolve().parents[1] / "docs" / "switching-from-scipy.md"
BEGIN, END = "<!-- BEGIN generated:scipy-suite -->", "<!-- END generated:scipy-suite -->"


def test_docs_table_is_measured(suite):
    """docs/switching-from-scipy.md shows this run's counts (so the page
    cannot go stale); ``RIGIDKIT_WRITE_TABLES=1`` rewrites it."""
    per, _ = suite
    table = scipy_suite.docs_table(per)
    text = DOC.read_text(encoding="utf-8")
    m = re.search(re.escape(BEGIN) + r"\n(.*?)\n" + re.escape(END), text, re.S)
    assert m, f"{DOC.name}: markers {BEGIN} ... {END} not found"
    if os.environ.get("RIGIDKIT_WRITE_TABLES"):
        DOC.write_text(text[: m.start(1)] + table + text[m.end(1) :], encoding="utf-8")
        return
    assert m.group(1) == table, f"{DOC.name}'s table differs from this run; RIGIDKIT_WRITE_TABLES=1 rewrites it"
