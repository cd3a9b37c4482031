"""The registry (rigidkit._registry) is the one source of each fact about a
public gufunc-backed function: a second copy that disagrees with it cannot be
imported, and the modules it replaces no longer hold their own copies.
"""

from __future__ import annotations

import ast
import functools
import inspect
import pathlib

import numpy as np
import pytest

import rigidkit as rk
from rigidkit import _registry
from rigidkit._kernels import _gufuncs as gu

SRC = pathlib.Path(rk.__file__).resolve().parent


@pytest.mark.parametrize("row", list(_registry.ROWS.values()), ids=str)
def test_every_row_is_a_public_function_checked_against_it(row):
    """Each row names a public function of rigidkit.__all__, which the
    family module registered (checked at import): re-checking passes."""
    assert row.name in rk.__all__
    func = getattr(rk, row.name)
    assert _registry.checked(func) is func  # the wrapper itself, no layer in between
    for uf, xpf, _ in row.variants():
        assert isinstance(uf, np.ufunc) and getattr(gu, uf.__name__) is uf
        assert callable(xpf)
        params = [p for p in inspect.signature(xpf).parameters.values() if p.default is p.empty]
        assert len(params) == uf.nin, (uf.__name__, params)


def _copy(func, doc=None, name=None):
    """A function with ``func``'s parameters and another docstring or name."""

    @functools.wraps(func)
    def f(*args, **kwargs):
        return func(*args, **kwargs)

    f.__doc__ = func.__doc__ if doc is None else doc
    f.__name__ = func.__name__ if name is None else name
    return f


def test_a_docstring_signature_that_differs_cannot_be_imported():
    wrong = _copy(rk.quat_mul, doc=rk.quat_mul.__doc__.replace("Signature: (4),(4)->(4)", "Signature: (4),(3)->(4)"))
    with pytest.raises(ImportError, match="Signature"):
        _registry.checked(wrong)
    missing = _copy(rk.quat_mul, doc="Hamilton product, without a Signature line.")
    with pytest.raises(ImportError, match="Signature"):
        _registry.checked(missing)


def test_parameters_that_differ_from_the_row_cannot_be_imported():
    def quat_mul(p, r, /):
        """Signature: (4),(4)->(4)"""

    with pytest.raises(ImportError, match="registry row"):
        _registry.checked(quat_mul)

    def matrix_inv(R_AB, /, *, tolerance=None):
        """Signature: (3,3),()->(3,3)"""

    with pytest.raises(ImportError, match="registry row"):
        _registry.checked(matrix_inv)


def test_a_kind_whose_core_differs_from_the_gufunc_cannot_be_registered():
    """The operand kinds' core shapes are checked against the gufunc's
    signature: a quaternion operand on a (3) input is refused."""
    with pytest.raises(ImportError, match="core"):
        _registry.Row("quat_apply", gu.quat_apply, None, [("q_AB", "quat"), ("v_B", "quat")])
    with pytest.raises(ImportError, match="inputs"):
        _registry.Row("quat_apply", gu.quat_apply, None, [("q_AB", "quat")])


def test_describe_names_the_operands_of_every_variant():
    for row in _registry.ROWS.values():
        for uf, _, _ in row.variants():
            public, operands = _registry.describe(uf)
            assert public == row.name
            assert [n for n, _ in operands] == [o.name for o in row.operands] + [None] * len(row.filled)


def _imports(path):
    """(module imported, names) of every import statement in ``path``, at any depth."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            out.append(("." * node.level + (node.module or ""), [a.name for a in node.names]))
        elif isinstance(node, ast.Import):
            out.extend((a.name, []) for a in node.names)
    return out


@pytest.mark.parametrize("name", ["_policy.py", "_errors.py", "_registry.py", "_xp/_common.py"])
def test_lower_layers_do_not_import_dispatch(name):
    """_policy < _xp < _errors < _registry < _dispatch: no module below
    _dispatch imports it (the old _errors <-> _dispatch cycle), and _policy
    imports nothing of rigidkit."""
    found = _imports(SRC / name)
    assert not any(m.endswith("_dispatch") or "_dispatch" in names for m, names in found), found
    if name == "_policy.py":
        assert not any(m.startswith(".") for m, _ in found), found


FUNCTIONAL = ["matrices.py", "quaternions.py", "axis_angle.py", "euler.py", "coordinates.py", "poses.py"]


@pytest.mark.parametrize("name", FUNCTIONAL)
def test_functional_modules_import_no_private_name_of_a_sibling(name):
    """The shared rules come from the private modules (_policy, _registry,
    _errors), not from a sibling's private names (matrices._tol, _compute_char)."""
    siblings = {f".{f.removesuffix('.py')}" for f in FUNCTIONAL}
    for module, names in _imports(SRC / name):
        if module in siblings:
            assert not [n for n in names if n.startswith("_")], (module, names)


def test_two_functions_behind_one_gufunc_keep_their_names(monkeypatch):
    """A second public function over is_rotation's gufunc (as an
    orthonormality(R) would be) gets its own messages: the call names its
    row by the pair (gufunc, _xp function)."""
    from rigidkit import _dispatch
    from rigidkit._xp import matrices as xpm

    xpf = functools.partial(xpm.rotation_deviation)
    other = _registry.Row("orthonormality", gu.rotation_deviation, xpf, [("M", "mat")])
    monkeypatch.setitem(_registry._BY_CALL, (gu.rotation_deviation, xpf), other)
    with pytest.raises(ValueError, match=r"^orthonormality: M must have shape \(\.\.\., 3, 3\); got \(2, 2\)$"):
        _dispatch.call(gu.rotation_deviation, xpf, np.eye(2))
    with pytest.raises(ValueError, match=r"^is_rotation: R must have shape \(\.\.\., 3, 3\); got \(2, 2\)$"):
        rk.is_rotation(np.eye(2))
