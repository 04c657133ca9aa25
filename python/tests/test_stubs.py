"""The type stubs (formbench/__init__.pyi) describe the real module: same names, same members,
and every public function and class has a docstring."""

import ast
import os

import formbench as fb

STUB = os.path.join(os.path.dirname(fb.__file__), "__init__.pyi")
HELPER_TYPES = {"LoadMetrics", "PhysicsDict", "Point", "Points", "F64", "F32", "Bools"}


def stub_tree():
    return ast.parse(open(STUB).read())


def test_stub_names_match_the_package():
    tree = stub_tree()
    names = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    assert names - HELPER_TYPES == set(fb.__all__)


def test_stub_members_exist():
    for node in stub_tree().body:
        if not isinstance(node, ast.ClassDef) or node.name in HELPER_TYPES:
            continue
        cls = getattr(fb, node.name)
        for item in node.body:
            name = getattr(item, "name", None) or getattr(getattr(item, "target", None), "id", None)
            if name and not name.startswith("__"):
                fields = getattr(cls, "__dataclass_fields__", {})
                assert hasattr(cls, name) or name in fields, f"{node.name}.{name} is in the stub only"


def test_docstrings():
    for name in fb.__all__:
        obj = getattr(fb, name)
        if callable(obj):
            doc = (obj.__doc__ or "").strip().splitlines()
            if doc and doc[0].startswith(name + "("):  # pybind11's signature line
                doc = doc[1:]
            assert len(" ".join(doc).strip()) > 10, f"{name} has no docstring"
