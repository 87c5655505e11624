"""The .pyi stub and the docstrings describe the module as it is."""
import ast
import pathlib

import robicp
import robicp._robicp as ext

STUB = pathlib.Path(robicp.__file__).with_name("_robicp.pyi")


def stub_names():
    tree = ast.parse(STUB.read_text())
    names = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            names[node.name] = {n.name for n in node.body if isinstance(n, ast.FunctionDef)} | {
                n.target.id for n in node.body if isinstance(n, ast.AnnAssign)}
        elif isinstance(node, ast.FunctionDef):
            names[node.name] = None
    return names


def public(obj):
    return {n for n in dir(obj) if not n.startswith("_")} | ({"__init__", "__len__"} & set(vars(obj)))


def test_stub_lists_every_public_name_of_the_module():
    stub = stub_names()
    assert set(stub) == {n for n in dir(ext) if not n.startswith("_")}
    for cls in ("Cloud", "Reference", "Result", "Pipeline"):
        assert stub[cls] - {"__init__", "__len__"} == public(getattr(ext, cls)) - {"__init__", "__len__"}, cls


def test_every_function_and_class_has_a_docstring():
    for name in robicp.__all__:
        obj = getattr(robicp, name)
        assert obj.__doc__ and len(obj.__doc__.strip()) > 10, name
    for cls in (robicp.Cloud, robicp.Pipeline):
        for member in public(cls):
            doc = getattr(cls, member).__doc__
            assert doc and len(doc.strip()) > 10, f"{cls.__name__}.{member}"
