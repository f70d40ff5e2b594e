"""The README's quickstart is what CI runs."""

from __future__ import annotations

import re
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def test_ci_runs_exactly_the_readme_test_command():
    quickstart = (REPO / "README.md").read_text().split("## Quickstart", 1)[1]
    commands = re.search(r"```sh\n(.*?)```", quickstart, re.S).group(1).strip().splitlines()  # type: ignore[union-attr]
    install, test, runtime_only = commands
    ci = [line.strip() for line in (REPO / ".ci" / "run").read_text().splitlines() if not line.startswith("#")]
    assert test in ci
    assert install.split(" && ")[0] in " ".join(ci).replace("python -m pip install --quiet", "pip install")
    assert runtime_only == ".ci/runtime-only" and any(line.startswith(runtime_only) for line in ci)
    assert any(line.startswith("for py in") and runtime_only in line for line in ci)


def test_every_relative_link_in_the_docs_resolves():
    for doc in [REPO / "README.md", *(REPO / "docs").rglob("*.md")]:
        for target in re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", doc.read_text()):
            if not re.match(r"[a-z]+://", target):
                assert (doc.parent / target).exists(), f"{doc.relative_to(REPO)} links {target}"
