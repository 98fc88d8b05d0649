"""The type stubs shipped in the wheel (tailsit/__init__.pyi) cover the module: every
public function, class and method a user can call is declared there (editors and type
checkers read the stubs, not the compiled module)."""
import ast
import inspect
import pathlib

import tailsit


def _stubs():
    path = pathlib.Path(tailsit.__file__).with_name("__init__.pyi")
    assert path.is_file(), f"the wheel ships no stubs at {path}"
    tree = ast.parse(path.read_text())
    top, members, nodes = set(), {}, {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            top.add(node.name)
            nodes[node.name] = node
        elif isinstance(node, (ast.Assign, ast.AnnAssign)):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            top.update(t.id for t in targets if isinstance(t, ast.Name))
        if isinstance(node, ast.ClassDef):
            members[node.name] = {n.name for n in node.body if isinstance(n, ast.FunctionDef)}
            for n in node.body:
                if isinstance(n, ast.FunctionDef):
                    nodes[f"{node.name}.{n.name}"] = n
    return top, members, nodes


def test_every_public_name_and_method_has_a_stub():
    top, members, _ = _stubs()
    # the submodules carry their own annotations in their .py files
    modules = {"study", "ipopt"}
    public = {n for n in dir(tailsit) if not n.startswith("_")} - modules
    assert public - top == set(), f"no stub for {sorted(public - top)}"
    for cls in ("Vehicle", "TransitionNlp"):
        have = {n for n in dir(getattr(tailsit, cls)) if not n.startswith("_")}
        assert have - members[cls] == set(), f"{cls}: no stub for {sorted(have - members[cls])}"


def test_stub_parameters_are_the_functions_own():
    # the names (in order) a stub declares are those the compiled function takes, so a
    # keyword argument written from the stubs is accepted
    _, _, nodes = _stubs()
    checked = 0
    for name, node in nodes.items():
        if not isinstance(node, ast.FunctionDef) or node.name == "__init__":
            continue
        owner, _, attr = name.rpartition(".")
        scope = getattr(tailsit, owner) if owner else tailsit
        if isinstance(inspect.getattr_static(scope, attr, None), property):
            continue
        obj = getattr(scope, attr)
        try:
            real = [p for p in inspect.signature(obj).parameters if p not in ("self", "cls")]
        except (TypeError, ValueError):
            continue
        a = node.args
        stub = [x.arg for x in a.posonlyargs + a.args + a.kwonlyargs if x.arg not in ("self", "cls")]
        assert real == stub, f"{name}: the function takes {real}, the stub declares {stub}"
        checked += 1
    assert checked >= 30, checked
