"""The type stubs shipped in the wheel (tailsit/__init__.pyi) cover the module: every
public function, class and method a user can call is declared there (editors and type
checkers read the stubs, not the compiled module)."""
import ast
import pathlib

import tailsit


def _stubs():
    path = pathlib.Path(tailsit.__file__).with_name("__init__.pyi")
    assert path.is_file(), f"the wheel ships no stubs at {path}"
    tree = ast.parse(path.read_text())
    top, members = set(), {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            top.add(node.name)
        elif isinstance(node, (ast.Assign, ast.AnnAssign)):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            top.update(t.id for t in targets if isinstance(t, ast.Name))
        if isinstance(node, ast.ClassDef):
            members[node.name] = {n.name for n in node.body if isinstance(n, ast.FunctionDef)}
    return top, members


def test_every_public_name_and_method_has_a_stub():
    top, members = _stubs()
    # the submodules carry their own annotations in their .py files
    modules = {"study", "ipopt"}
    public = {n for n in dir(tailsit) if not n.startswith("_")} - modules
    assert public - top == set(), f"no stub for {sorted(public - top)}"
    for cls in ("Vehicle", "TransitionNlp"):
        have = {n for n in dir(getattr(tailsit, cls)) if not n.startswith("_")}
        assert have - members[cls] == set(), f"{cls}: no stub for {sorted(have - members[cls])}"
