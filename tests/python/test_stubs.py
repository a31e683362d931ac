"""The type stubs (experiments/python/biped.pyi, beside the built module): they name exactly the
module's functions, classes, members and parameters, mypy --strict accepts a script written against
them, and refuses calls of the wrong types."""
import ast
import inspect
import os
import re
import shutil
import subprocess

import pytest

import biped

STUB = os.path.join(os.path.dirname(biped.__file__), "biped.pyi")
TYPING = os.path.join(os.path.dirname(__file__), "typing")
# Names of the stub that are not in the module: type aliases and the controller protocol.
STUB_ONLY = {"PathLike", "Vector", "ArrayLike", "Overrides", "Stance", "Controller", "ControllerArgument"}


def stub_tree():
    with open(STUB) as f:
        return ast.parse(f.read())


def stub_parameters(function):
    a = function.args
    names = [p.arg for p in a.posonlyargs + a.args if p.arg != "self"]
    return names + (["*"] if a.kwonlyargs else []) + [p.arg for p in a.kwonlyargs]


def module_parameters(function):
    """Parameter names of a pybind11 function, from its signature line (name(a: T, *, b: T = x) -> R)."""
    line = function.__doc__.splitlines()[0]
    inner = line[line.index("(") + 1:line.rindex(") ->")]
    parts, depth, current = [], 0, ""
    for ch in inner:
        depth += ch in "([{"
        depth -= ch in ")]}"
        if ch == "," and depth == 0:
            parts.append(current)
            current = ""
        else:
            current += ch
    parts.append(current)
    names = [re.split(r"[:=]", p.strip())[0].strip() for p in parts if p.strip()]
    return [n for n in names if n != "self"]


def public(namespace):
    return {n for n in namespace if not n.startswith("_")}


def test_the_stub_names_exactly_the_modules_functions_and_classes():
    tree = stub_tree()
    stub_names = {node.name for node in tree.body if isinstance(node, (ast.FunctionDef, ast.ClassDef))}
    stub_names |= {t.id for node in tree.body if isinstance(node, ast.Assign) for t in node.targets}
    module_names = public(dir(biped))
    assert stub_names - STUB_ONLY == module_names


def test_every_function_and_method_has_the_modules_parameters():
    checked = 0
    for node in stub_tree().body:
        if isinstance(node, ast.FunctionDef):
            assert stub_parameters(node) == module_parameters(getattr(biped, node.name)), node.name
            checked += 1
        if isinstance(node, ast.ClassDef) and node.name not in STUB_ONLY:
            cls = getattr(biped, node.name)
            members = {m.name: m for m in node.body if isinstance(m, ast.FunctionDef)}
            if issubclass(cls, Exception):
                continue
            module_members = public(vars(cls)) | ({"__init__"} if "__init__" in members else set())
            assert set(members) == module_members, node.name
            for name, member in members.items():
                attribute = inspect.getattr_static(cls, name)
                if isinstance(attribute, property):
                    assert any(isinstance(d, ast.Name) and d.id == "property" for d in member.decorator_list), \
                        f"{node.name}.{name} is a property"
                else:
                    assert stub_parameters(member) == module_parameters(attribute), f"{node.name}.{name}"
                checked += 1
    assert checked > 80


def mypy(script, tmp_path):
    if not shutil.which("mypy"):
        pytest.fail("mypy is not installed (scripts/install-deps.sh installs the Debian package mypy)")
    env = dict(os.environ, MYPYPATH=os.path.dirname(STUB))
    return subprocess.run(["mypy", "--strict", "--no-error-summary", "--cache-dir", str(tmp_path / "cache"),
                           os.path.join(TYPING, script)], capture_output=True, text=True, env=env, timeout=300)


def test_mypy_accepts_a_script_written_against_the_stubs(tmp_path):
    done = mypy("typed_usage.py", tmp_path)
    assert done.returncode == 0, done.stdout + done.stderr


def test_mypy_refuses_calls_of_the_wrong_types(tmp_path):
    done = mypy("type_errors.py", tmp_path)
    with open(os.path.join(TYPING, "type_errors.py")) as f:
        expected = {i + 1 for i, line in enumerate(f) if "# E:" in line}
    reported = {int(m.group(1)) for m in re.finditer(r"type_errors\.py:(\d+): error", done.stdout)}
    assert reported == expected, done.stdout
