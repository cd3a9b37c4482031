"""The examples in docstrings, in the README and in docs/*.md run as tests.

A docs page may need something that is optional (a peer library such as
pytransform3d, or a rigidkit name not merged yet).  It says so in an HTML
comment, which the rendered page hides:

- ``<!-- requires: scipy pytransform3d -->`` on a line of its own before the
  first code block applies to the whole page;
- the same comment on the line just above a ```` ```python ```` block applies
  to that block only.

A requirement is a module name (``transforms3d``), a module attribute
(``rigidkit.Pose``), or an installed distribution that has no module of its
own (``dist:example-robot-data``, data only).  What is missing is skipped, and the skip says why.
The blocks of one page run in order in one namespace, like a session.
"""

from __future__ import annotations

import contextlib
import doctest
import importlib
import importlib.metadata
import pathlib
import pkgutil
import re
import sys

import pytest

import rigidkit

# Every module of the package, found rather than listed (a module added later
# is checked too); its docstring examples run.  The modules that have none
# are named here, and the test holds them to that: each other module has
# examples, and each of these has none, so the list cannot go stale.
MODULES = sorted(
    ["rigidkit"] + [m.name for m in pkgutil.walk_packages(rigidkit.__path__, "rigidkit.") if m.name != "rigidkit.__main__"]
)
WITHOUT_EXAMPLES = {
    "rigidkit",  # the package re-exports; each public name is checked on its own below
    "rigidkit.cli",  # the command line: tests/test_cli.py and the docs run it
    "rigidkit.cli.batch",
    "rigidkit.cli.forms",
    "rigidkit.cli.frames",
    "rigidkit.cli.parser",
    "rigidkit.cli.report",
    "rigidkit.cli.text",
    "rigidkit._dispatch",
    "rigidkit._errors",
    "rigidkit._frames",
    "rigidkit._kernels",
    "rigidkit._kernels._gufuncs",
    "rigidkit._xp",
    "rigidkit._xp._common",
    "rigidkit._xp.axis_angle",
    "rigidkit._xp.coordinates",
    "rigidkit._xp.euler",
    "rigidkit._xp.matrices",
    "rigidkit._xp.poses",
    "rigidkit._xp.quaternions",
}
ROOT = pathlib.Path(__file__).resolve().parents[1]
DOCS = sorted((ROOT / "docs").glob("*.md"))
FLAGS = doctest.NORMALIZE_WHITESPACE | doctest.ELLIPSIS

_REQUIRES = re.compile(r"^<!--\s*requires:\s*(.*?)\s*-->\s*$", re.MULTILINE)  # on a line of its own
_BLOCK = re.compile(r"^```python\n(.*?)^```", re.DOTALL | re.MULTILINE)


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    if name == "rigidkit.plot":
        pytest.importorskip("matplotlib")
    if name == "rigidkit.urdf":
        pytest.importorskip("yourdfpy")
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE, raise_on_error=False)
    assert result.failed == 0
    if name in WITHOUT_EXAMPLES:
        assert result.attempted == 0, f"{name} has examples now: take it out of WITHOUT_EXAMPLES"
    else:
        assert result.attempted > 0, f"{name} has no docstring example"


def test_every_public_module_is_checked():
    """The modules behind rigidkit.__all__ are among those whose examples run."""
    behind = {getattr(rigidkit, n).__module__ for n in rigidkit.__all__}
    assert behind <= set(MODULES) - WITHOUT_EXAMPLES, behind - (set(MODULES) - WITHOUT_EXAMPLES)


@pytest.mark.parametrize("name", rigidkit.__all__)
def test_every_public_name_has_an_example_that_runs(name):
    """Each public name's own docstring (not its module's, not a method's)
    has at least one ``>>>`` example, and they all pass.  They run in a
    fresh namespace: an example imports what it uses."""
    obj = getattr(rigidkit, name)
    tests = doctest.DocTestFinder(recurse=False).find(obj, name, module=False, globs={})
    runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE)
    for test in tests:
        runner.run(test)
    assert runner.tries >= 1, f"{name} has no >>> example in its docstring"
    assert runner.failures == 0, name


def test_readme_examples():
    text = (ROOT / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert blocks, "README has no python example"
    parser = doctest.DocTestParser()
    runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE)
    for i, block in enumerate(blocks):
        runner.run(parser.get_doctest(block, {}, f"README block {i}", "README.md", 0))
    assert runner.failures == 0 and runner.tries > 0


def missing(requirements):
    """The requirements (``module``, ``module.attr`` or ``dist:name``) that are not available."""
    out = []
    for req in requirements:
        if req.startswith("dist:"):
            try:
                importlib.metadata.distribution(req[len("dist:") :])
            except importlib.metadata.PackageNotFoundError:
                out.append(req)
            continue
        try:
            importlib.import_module(req)
            continue
        except ImportError:
            pass
        mod, _, attr = req.rpartition(".")
        try:
            if mod and hasattr(importlib.import_module(mod), attr):
                continue
        except ImportError:
            pass
        out.append(req)
    return out


def doc_blocks(text):
    """(requirements of the page, [(line, requirements of the block, code)])."""
    first = _BLOCK.search(text)
    head = text[: first.start()] if first else text
    page = [r for m in _REQUIRES.finditer(head) for r in m.group(1).split()]
    blocks = []
    for m in _BLOCK.finditer(text):
        before = text[: m.start()].rstrip("\n").rsplit("\n", 1)[-1]
        own = _REQUIRES.fullmatch(before.strip())
        reqs = own.group(1).split() if own and m.start() != first.start() else []
        blocks.append((text.count("\n", 0, m.start()) + 1, reqs, m.group(1)))
    return page, blocks


def test_doc_blocks_reads_requirements():
    text = (
        "<!-- requires: scipy -->\n# t\nsay `<!-- requires: x -->` inline\n```python\n>>> 1\n1\n```\n"
        "<!-- requires: rigidkit.Nope -->\n```python\n>>> 2\n2\n```\n"
    )
    page, blocks = doc_blocks(text)
    assert page == ["scipy"]
    assert [b[1] for b in blocks] == [[], ["rigidkit.Nope"]]
    assert missing(["rigidkit.Nope", "no_such_module_xyz", "rigidkit.rotx", "numpy", "dist:numpy", "dist:no-such-dist-xyz"]) == [
        "rigidkit.Nope",
        "no_such_module_xyz",
        "dist:no-such-dist-xyz",
    ]


def test_docs_skip_only_for_optional_peers():
    """A page may skip for a peer library that is not installed, never for a
    rigidkit name (everything the docs show is in rigidkit), and error
    messages are shown as the library prints them, so no example hides them
    behind IGNORE_EXCEPTION_DETAIL."""
    for path in [*DOCS, ROOT / "README.md"]:
        text = path.read_text()
        for m in _REQUIRES.finditer(text):
            stale = [r for r in m.group(1).split() if r.partition(".")[0] == "rigidkit"]
            assert not stale, f"{path.name} requires {stale}, which rigidkit has"
        assert "IGNORE_EXCEPTION_DETAIL" not in text, path.name


def test_docs_exist():
    names = {p.name for p in DOCS}
    assert {"index.md", "conventions.md", "tour.md", "accuracy.md", "speed.md", "coming-from.md"} <= names


@pytest.mark.parametrize("path", DOCS, ids=lambda p: p.name)
def test_docs_examples(path):
    text = path.read_text()
    page, blocks = doc_blocks(text)
    if gone := missing(page):
        pytest.skip(f"{path.name} needs {', '.join(gone)}")
    parser = doctest.DocTestParser()
    runner = doctest.DocTestRunner(optionflags=FLAGS)
    globs = {"__name__": f"docs_{path.stem}"}
    skipped = []
    # The pages are written for JAX's default configuration (float32), which
    # the float64 backends of other tests switch (tests/backends.py).
    jax = sys.modules.get("jax")
    with jax.enable_x64(False) if jax is not None else contextlib.nullcontext():
        for line, reqs, code in blocks:
            if gone := missing(reqs):
                skipped.append(f"line {line} needs {', '.join(gone)}")
                continue
            test = parser.get_doctest(code, globs, f"{path.name}:{line}", str(path), line - 1)
            runner.run(test, clear_globs=False)
            globs = test.globs  # DocTest copies its globals: carry them to the next block
    assert runner.failures == 0
    if blocks and runner.tries == 0:
        pytest.skip(f"{path.name}: no examples ran ({'; '.join(skipped) or 'none written'})")


def test_convention_pictures_are_made_by_the_plotting_code(tmp_path):
    """docs/make_pictures.py draws every picture docs/conventions.md shows."""
    pytest.importorskip("matplotlib")
    import importlib.util

    spec = importlib.util.spec_from_file_location("make_pictures", ROOT / "docs" / "make_pictures.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    made = module.main(tmp_path)
    shown = re.findall(r"\]\(img/([^)]+\.png)\)", (ROOT / "docs" / "conventions.md").read_text())
    assert shown and set(shown) <= set(made)
    for name in made:
        assert (ROOT / "docs" / "img" / name).exists(), f"docs/img/{name} is not committed"
        assert (tmp_path / name).stat().st_size > 10_000  # a real picture, not an empty canvas
