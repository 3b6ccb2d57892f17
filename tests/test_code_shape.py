"""Code shape: no function in ``src/`` longer than 80 lines without a stated reason.

Convention: a function's length is its lines from ``def`` to its last line, minus its
docstring (documentation is not what makes a function hard to read). A function longer than
:data:`MAX_LINES` must say why in its docstring, on a line that starts with ``long:``, e.g.
``long: the four steps of Section III share their intermediate arrays``. Run this file alone
(``pytest tests/test_code_shape.py``) to list the offenders.
"""

import ast
import pathlib

ROOT = pathlib.Path(__file__).resolve().parents[1] / "src"
MAX_LINES = 80


def function_lengths(path: pathlib.Path):
    """``(name, first line, length without docstring, docstring)`` of every function."""
    tree = ast.parse(path.read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
            length = node.end_lineno - node.lineno + 1
            doc = ast.get_docstring(node) or ""
            first = node.body[0]
            if doc and isinstance(first, ast.Expr):
                length -= first.end_lineno - first.lineno + 1
            yield node.name, node.lineno, length, doc


def long_functions_without_a_reason() -> list[str]:
    bad = []
    for path in sorted(ROOT.rglob("*.py")):
        for name, line, length, doc in function_lengths(path):
            has_reason = any(s.strip().startswith("long:") for s in doc.splitlines())
            if length > MAX_LINES and not has_reason:
                bad.append(f"{path.relative_to(ROOT)}:{line} {name}: {length} lines")
    return bad


def test_no_function_over_80_lines_without_a_reason():
    assert not long_functions_without_a_reason()


def test_the_check_sees_a_long_function(tmp_path):
    body = "\n".join(f"    x{k} = {k}" for k in range(MAX_LINES))
    path = tmp_path / "m.py"
    path.write_text(f'def f():\n    """Doc."""\n{body}\n')
    assert [length for *_, length, _ in function_lengths(path)] == [MAX_LINES + 1]
    path.write_text(f'def f():\n    """Doc.\n\n    long: a reason.\n    """\n{body}\n')
    ((_, _, length, doc),) = function_lengths(path)
    assert length == MAX_LINES + 1 and "long: a reason." in doc
