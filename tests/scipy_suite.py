"""Run scipy's installed scipy.spatial.transform tests against rigidkit.scipy.

Two roles in one module:

- a pytest plugin (``-p scipy_suite``) for a pytest run on scipy's INSTALLED
  test files (never copied here): at ``pytest_configure``, before any test
  module is imported, it puts rigidkit.scipy's classes in
  ``scipy.spatial.transform`` (the names of :data:`SUBSTITUTES` that have a
  rigidkit class), so ``from scipy.spatial.transform import Rotation`` in
  those files gets rigidkit's.  It marks the tests of :data:`OUT_OF_SCOPE`
  skipped and writes every test's outcome to the JSON file named by
  ``$RIGIDKIT_SCIPY_RESULTS``.  scipy's own ``conftest.py`` (its ``xp``
  fixture, NumPy backend at least) is loaded by pytest because the files are
  run in place, inside the installed scipy package.
- :func:`run_suite` (for tests/test_scipy_suite.py): that pytest run in a
  subprocess, and the counts per file.

The table of substituted classes is :data:`SUBSTITUTES`: a class whose
rigidkit implementation is not merged is ``None``; the files that test it
are still run and counted, but their pass rate is asserted only once every
class they test is substituted (:data:`FILES`).
"""

from __future__ import annotations

import importlib
import json
import os
import re
import subprocess
import sys
from pathlib import Path

# scipy.spatial.transform name -> "module:attribute" of rigidkit's class (None: not yet).
SUBSTITUTES = {
    "Rotation": "rigidkit.scipy:Rotation",
    "Slerp": "rigidkit.scipy:Slerp",
    "RotationSpline": "rigidkit.scipy:RotationSpline",
    "RigidTransform": "rigidkit.scipy:RigidTransform",
}

# scipy's installed test file -> the classes it tests (its pass rate is asserted
# when all of them are substituted).
FILES = {
    "test_rotation.py": ("Rotation", "Slerp"),
    "test_rotation_groups.py": ("Rotation",),
    "test_rotation_spline.py": ("RotationSpline",),
    "test_rigid_transform.py": ("RigidTransform",),
}

# The scipy releases these files are known to pass with (pyproject's test extra pins the same).
SCIPY_RANGE = ((1, 17), (1, 18))

_PRIVATE = "exercises scipy's private backends (_rotation_cy / _rotation_xp / Rotation._backend), not the public API"

# "file::test function" -> why it is out of scope (these are not run).
_HELPER = (
    "tests one of scipy's private helper functions (imported from scipy.spatial.transform._rotation_spline / "
    "_rigid_transform), not a substituted class: it would pass whatever rigidkit.scipy does"
)
OUT_OF_SCOPE = {
    "test_rotation.py::test_cython_backend_selection": _PRIVATE,
    "test_rotation_spline.py::test_angular_rate_to_rotvec_conversions": _HELPER,
    "test_rotation_spline.py::test_angular_rate_nonlinear_term": _HELPER,
    "test_rotation_spline.py::test_create_block_3_diagonal_matrix": _HELPER,
    "test_rigid_transform.py::test_normalize_dual_quaternion": _HELPER,
}

# The counts of the last run_suite in this process (printed by tests/conftest.py).
RESULTS = {}

# The assertion: at least this share of the in-scope tests that ran pass.
PASS_RATE = 0.95


def enabled(file):
    """Whether every class ``file`` tests is substituted."""
    return all(SUBSTITUTES[c] is not None for c in FILES[file])


def test_key(nodeid):
    """'…/test_rotation.py::test_x[param]' -> 'test_rotation.py::test_x'."""
    path, _, name = nodeid.partition("::")
    return Path(path).name + "::" + re.sub(r"\[.*\]$", "", name)


def scipy_tests_dir():
    import scipy.spatial.transform

    return Path(scipy.spatial.transform.__file__).parent / "tests"


def scipy_version():
    import scipy

    return tuple(int(p) for p in re.findall(r"\d+", scipy.__version__)[:2])


# -- the plugin ----------------------------------------------------------------

_outcomes = {}


def _function(attr):
    for kind in (staticmethod, classmethod):
        if isinstance(attr, kind):
            return attr.__func__
    if isinstance(attr, property):
        return attr.fget
    return attr


def _register_capabilities(ours, theirs):
    """scipy's test files mark tests by the array backends a method supports
    (make_xp_pytest_marks looks each method up in scipy's capabilities
    table): our methods get the entries of scipy's of the same name."""
    from scipy._lib._array_api import xp_capabilities_table as table

    for name, attr in vars(theirs).items():
        f = _function(attr)
        if f in table and name in vars(ours):
            table[_function(vars(ours)[name])] = table[f]


def pytest_configure(config):
    import scipy.spatial.transform as sst

    for name, target in SUBSTITUTES.items():
        if target is None:
            continue
        module, _, attr = target.partition(":")
        ours = getattr(importlib.import_module(module), attr)
        _register_capabilities(ours, getattr(sst, name))
        setattr(sst, name, ours)


def pytest_collection_modifyitems(config, items):
    import pytest

    for item in items:
        reason = OUT_OF_SCOPE.get(test_key(item.nodeid))
        if reason is not None:
            item.add_marker(pytest.mark.skip(reason=f"out of scope: {reason}"))


def pytest_runtest_logreport(report):
    key = report.nodeid
    if report.when == "call" or report.outcome != "passed":
        prev = _outcomes.get(key)
        if prev is None or prev == "passed":
            _outcomes[key] = report.outcome
            if report.outcome == "failed":
                _outcomes[key + "#why"] = str(report.longrepr).strip().splitlines()[-1][:300]


def pytest_collectreport(report):
    if report.failed:
        _outcomes[report.nodeid + "::<collection>"] = "failed"


def pytest_sessionfinish(session, exitstatus):
    path = os.environ.get("RIGIDKIT_SCIPY_RESULTS")
    if path:
        Path(path).write_text(json.dumps(_outcomes, indent=0))


# -- the runner ------------------------------------------------------------------


def run_suite(results_path, timeout=900):
    """Run scipy's four installed test files in a subprocess with this plugin;
    return {file: counts} (see :func:`count`) and the raw outcomes."""
    tests = scipy_tests_dir()
    env = dict(os.environ, RIGIDKIT_SCIPY_RESULTS=str(results_path))
    here = str(Path(__file__).resolve().parent)
    env["PYTHONPATH"] = here + os.pathsep + env.get("PYTHONPATH", "")
    import pytest

    # pytest >= 9 deprecates a zip passed to parametrize (scipy's test_rotation_groups does):
    # a warning about scipy's file, not about what it tests.
    quiet = ["-W", "ignore::pytest.PytestRemovedIn10Warning"] if hasattr(pytest, "PytestRemovedIn10Warning") else []
    cmd = [
        sys.executable, "-m", "pytest", "-q", "-p", "scipy_suite", "-p", "no:cacheprovider", *quiet,
        "--rootdir", str(tests), "-c", os.devnull, "-o", "addopts=",
        *(str(tests / f) for f in FILES),
    ]
    proc = subprocess.run(cmd, cwd=tests, env=env, capture_output=True, text=True, timeout=timeout)
    outcomes = json.loads(Path(results_path).read_text()) if Path(results_path).exists() else {}
    return count(outcomes), outcomes, proc


def count(outcomes):
    """{file: {passed, failed, skipped, out_of_scope, deviations, undocumented, total}}."""
    from rigidkit.scipy import DEVIATIONS

    per = {f: dict(passed=0, failed=0, skipped=0, out_of_scope=0, deviations=0, total=0, undocumented=[]) for f in FILES}
    for nodeid, outcome in outcomes.items():
        if nodeid.endswith("#why"):
            continue
        key = test_key(nodeid)
        f = key.split("::")[0]
        if f not in per:
            continue
        c = per[f]
        c["total"] += 1
        if key in OUT_OF_SCOPE:
            c["out_of_scope"] += 1
        elif outcome == "passed":
            c["passed"] += 1
        elif outcome == "skipped":
            c["skipped"] += 1
        else:
            c["failed"] += 1
            if key in DEVIATIONS:
                c["deviations"] += 1
            else:
                c["undocumented"].append(nodeid)
    return per


def summary_lines(per):
    lines = []
    for f, c in per.items():
        ran = c["passed"] + c["failed"]
        rate = c["passed"] / ran if ran else 0.0
        state = "asserted" if enabled(f) else "not asserted: " + ", ".join(
            k for k in FILES[f] if SUBSTITUTES[k] is None) + " not in rigidkit.scipy yet"
        lines.append(
            f"{f}: {c['passed']} passed, {c['failed']} failed ({c['deviations']} documented deviations), "
            f"{c['skipped']} skipped, {c['out_of_scope']} out of scope, of {c['total']}; "
            f"pass rate {100 * rate:.1f}% ({state})"
        )
    return lines


def docs_table(per):
    """The per-file table of docs/switching-from-scipy.md (between its
    ``generated:scipy-suite`` markers), from a run's counts."""
    lines = [
        "| file | passed | failed (all documented) | skipped by scipy | out of scope | pass rate |",
        "|---|---:|---:|---:|---:|---:|",
    ]
    for f, c in per.items():
        ran = c["passed"] + c["failed"]
        rate = 100 * c["passed"] / ran if ran else 0.0
        lines.append(
            f"| {f} | {c['passed']} | {c['failed']} | {c['skipped']} | {c['out_of_scope']} | {rate:.1f} % |"
        )
    return "\n".join(lines)

