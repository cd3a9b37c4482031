"""The examples in docstrings and in the README run as tests."""

from __future__ import annotations

import doctest
import pathlib
import re

import pytest

import rigidkit
from rigidkit import _dispatch, _status, _xp, coordinates, euler, frames, matrices, pose, poses, quaternions, rotation

MODULES = [rigidkit, matrices, quaternions, coordinates, euler, poses, _status, _dispatch, _xp, frames, rotation, pose]
ROOT = pathlib.Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("module", MODULES, ids=lambda m: m.__name__)
def test_docstring_examples(module):
    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE, raise_on_error=False)
    assert result.failed == 0


def test_every_public_function_has_examples_or_is_documented():
    for name in rigidkit.__all__:
        doc = getattr(rigidkit, name).__doc__
        assert doc and len(doc.strip()) > 40, name


def test_readme_examples():
    text = (ROOT / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert blocks, "README has no python example"
    parser = doctest.DocTestParser()
    runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE)
    for i, block in enumerate(blocks):
        runner.run(parser.get_doctest(block, {}, f"README block {i}", "README.md", 0))
    assert runner.failures == 0 and runner.tries > 0
