"""The layout's promise: the runtime imports neither the training package nor
torch, and no module imports itself back."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

PYTHON = Path(__file__).resolve().parents[1] / "python"
RUNTIME = [
    "rprae_rt",
    "rprae_rt.dtw",
    "rprae_rt.trajectory",
    "rprae_rt.nao",
    "rprae_rt.cli",
    "rprae_rt.bundle",
    "rprae_rt.model",
    "rprae_rt.manifest",
    "rprae_rt.lexicon",
    "rprae_rt.reading",
    "rprae_rt.batch",
    "rprae_rt.vocabulary",
]


def import_graph() -> dict[str, set[str]]:
    """Module -> the project modules it imports anywhere in its body (function-level imports included)."""
    modules = {".".join(p.relative_to(PYTHON).with_suffix("").parts): p for p in PYTHON.glob("rprae_*/**/*.py")}
    graph: dict[str, set[str]] = {}
    for name, path in modules.items():
        deps = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if (
                isinstance(node, ast.ImportFrom)
                and node.module
                and node.module.split(".")[0] in ("rprae_rt", "rprae_train")
            ):
                deps |= {f"{node.module}.{a.name}" for a in node.names if f"{node.module}.{a.name}" in modules} or {
                    node.module
                }
            elif isinstance(node, ast.Import):
                deps |= {a.name for a in node.names if a.name in modules}
        graph[name] = {d for d in deps if d in modules and d != name and not d.endswith("__init__")}
    return graph


def test_no_module_imports_one_that_imports_it_back():
    graph = import_graph()
    assert {
        "rprae_train.reproduction.plan",
        "rprae_train.reproduction.report",
        "rprae_train.reproduction.reproduce",
    } <= set(graph)

    def reaches(start: str, goal: str, seen: set[str]) -> bool:
        return any(d == goal or (d not in seen and not seen.add(d) and reaches(d, goal, seen)) for d in graph[start])

    circles = sorted(m for m in graph if reaches(m, m, set()))
    assert circles == []
    assert not any(d.startswith("rprae_train") for m, deps in graph.items() if m.startswith("rprae_rt") for d in deps)


LAYERS = ("config", "data", "model", "training", "evaluation", "bundle", "reproduction", "cli")


def test_the_training_package_is_layers_each_importing_only_those_before_it():
    """data <- model <- training <- evaluation <- bundle <- reproduction <- cli: `ls` says where a change goes, and a
    stage never reaches forward into one that uses it."""
    top = sorted(p.stem for p in (PYTHON / "rprae_train").iterdir() if not p.name.startswith(("_", ".")))
    assert top == sorted(LAYERS)
    forward = {
        (m, d)
        for m, deps in import_graph().items()
        if m.startswith("rprae_train.")
        for d in deps
        if d.startswith("rprae_train.") and LAYERS.index(d.split(".")[1]) > LAYERS.index(m.split(".")[1])
    }
    assert forward == set()


def test_the_training_package_uses_only_the_runtimes_public_modules():
    """What both need (atomic writes, array checks) has a public home: rprae_rt.files, rprae_rt.arrays."""
    graph = import_graph()
    private = {m: sorted(d for d in deps if d.split(".")[-1].startswith("_")) for m, deps in graph.items()}
    assert {m: ds for m, ds in private.items() if m.startswith("rprae_train") and ds} == {}
    assert (
        "rprae_rt.files" in graph["rprae_train.training.train"]
        and "rprae_rt.arrays" in graph["rprae_train.training.train"]
    )


def test_runtime_imports_no_training_code_and_no_torch():
    code = (
        f"import sys\nfor m in {RUNTIME!r}: __import__(m)\nprint(sorted(m for m in sys.modules "
        "if m.split('.')[0] in ('torch', 'rprae_train')))"
    )
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert res.stdout.strip() == "[]"


def test_rprae_act_imports_no_torch_and_finds_the_training_commands(tmp_path):
    code = """
import sys
from rprae_rt import cli
assert cli.main(["act", "push red fast", "--json"]) == 0
print(sorted(m for m in sys.modules if m.split('.')[0] == 'torch'))
"""
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert res.stdout.strip().splitlines()[-1] == "[]"
    usage = subprocess.run(
        [sys.executable, "-m", "rprae_rt.cli", "--help"], capture_output=True, text=True, check=True
    ).stdout
    assert all(verb in usage for verb in ("act", "describe", "dtw", "train", "evaluate", "reproduce", "export"))


def test_training_package_ships_in_the_same_distribution_and_registers_its_commands():
    from importlib.metadata import distribution

    commands = {e.name: e.value for e in distribution("rprae").entry_points if e.group == "rprae.commands"}
    names = (
        *("train", "evaluate", "reproduce", "export", "add-word-encoder", "add-lexicon"),
        *("synonyms", "set-threshold", "set-neighbour-prior", "probe-embeddings"),
    )
    assert commands == {c: f"rprae_train.cli:register_{c.replace('-', '_')}" for c in names}
