"""The examples in the package's docstrings run, and the stubs name every public item."""

import ast
import doctest
from pathlib import Path

import neusoga
import neusoga.dask


def test_docstring_examples_run():
    for module in (neusoga, neusoga.dask):
        result = doctest.testmod(module)
        assert result.failed == 0, module.__name__


def test_stubs_cover_the_extension():
    stub = Path(neusoga.__file__).with_name("_neusoga.pyi")
    names = {
        node.name
        for node in ast.parse(stub.read_text()).body
        if isinstance(node, (ast.FunctionDef, ast.ClassDef))
    }
    public = {n for n in neusoga.__all__ if n != "__version__"}
    assert public <= names, public - names
    for cls in (neusoga.Model, neusoga.Abstraction, neusoga.Observation):
        assert cls.__doc__, cls
        for attr in dir(cls):
            if not attr.startswith("_"):
                assert getattr(cls, attr).__doc__, f"{cls.__name__}.{attr}"
