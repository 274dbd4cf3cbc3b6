"""No wide public functions: at most ten parameters unless the docstring says why.

An AST check over ``src/floquet_breathers`` (no import): every public function and every
public method of a public class (names without a leading underscore; ``self`` and ``cls``
not counted, ``*args`` and ``**kwargs`` counted as one each) has at most
:data:`MAX_PARAMETERS` parameters, or its docstring gives the reason under the marker
:data:`MARKER`.  The exceptions are listed only through that marker.
"""

from __future__ import annotations

import ast
from collections.abc import Iterator
from pathlib import Path

import pytest

SOURCE = Path(__file__).resolve().parents[1] / "src" / "floquet_breathers"
MAX_PARAMETERS = 10
MARKER = "Parameters beyond ten:"

Function = ast.FunctionDef | ast.AsyncFunctionDef


def parameter_count(node: Function, method: bool) -> int:
    """Parameters of ``node`` (``self`` / ``cls`` of a method not counted)."""
    args = node.args
    names = [*args.posonlyargs, *args.args, *args.kwonlyargs]
    static = any(isinstance(d, ast.Name) and d.id == "staticmethod"
                 for d in node.decorator_list)
    count = len(names) - (1 if method and names and not static else 0)
    return count + (args.vararg is not None) + (args.kwarg is not None)


def public_functions(tree: ast.Module) -> Iterator[tuple[str, Function, bool]]:
    """``(qualified name, node, is a method)`` of the module's public functions and of the
    public methods of its public classes (dunder methods count as public)."""
    for node in tree.body:
        if isinstance(node, Function) and not node.name.startswith("_"):
            yield node.name, node, False
        elif isinstance(node, ast.ClassDef) and not node.name.startswith("_"):
            for item in node.body:
                if isinstance(item, Function) and (not item.name.startswith("_")
                                                   or item.name.startswith("__")):
                    yield f"{node.name}.{item.name}", item, True


def wide_functions(source: str) -> list[str]:
    """Public functions of ``source`` wider than the limit without the marked reason."""
    out = []
    for name, node, method in public_functions(ast.parse(source)):
        count = parameter_count(node, method)
        if count > MAX_PARAMETERS and MARKER not in (ast.get_docstring(node) or ""):
            out.append(f"{name} ({count} parameters)")
    return out


def test_the_check_finds_a_wide_function_and_honours_the_marker():
    params = ", ".join(f"a{i}" for i in range(11))
    wide = f"def wide({params}):\n    'Doc.'\n"
    reasoned = f"def wide({params}):\n    '''Doc.\n\n    {MARKER} a reason.'''\n"
    method = f"class C:\n    def m(self, {', '.join(f'a{i}' for i in range(10))}):\n        pass\n"
    private = f"def _wide({params}):\n    pass\n"
    assert wide_functions(wide) == ["wide (11 parameters)"]
    assert wide_functions(reasoned) == []
    assert wide_functions(method) == []  # self is not counted: ten parameters
    assert wide_functions(private) == []
    assert wide_functions("def f(*args, **kwargs):\n    pass\n") == []


@pytest.mark.parametrize("path", sorted(SOURCE.rglob("*.py")),
                         ids=lambda p: str(p.relative_to(SOURCE)))
def test_no_public_function_has_more_than_ten_parameters(path):
    wide = wide_functions(path.read_text(encoding="utf-8"))
    assert not wide, (f"{path.relative_to(SOURCE)}: {', '.join(wide)}: take an options "
                      f"dataclass or the orbit, or say why in the docstring under "
                      f"{MARKER!r}")
