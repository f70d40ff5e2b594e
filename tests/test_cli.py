"""The `rprae` command."""

from __future__ import annotations

import re
import subprocess
import sys

import pytest


def rprae(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "rprae_rt.cli", *args], capture_output=True, text=True, timeout=120)


@pytest.mark.nao
def test_dtw_on_nao_finds_the_same_movement_as_nearest_neighbour(nao_data):
    res = rprae("dtw", "--data", str(nao_data))
    assert res.returncode == 0, res.stderr
    assert "432 trajectories" in res.stdout
    share = float(re.search(r"same movement \(verb, arm, speed\): ([\d.]+)%", res.stdout).group(1))
    assert share >= 95.0


def test_missing_data_is_a_clear_error(tmp_path):
    res = rprae("dtw", "--data", str(tmp_path))
    assert res.returncode == 2
    assert "is not a NAO dataset" in res.stderr and "Traceback" not in res.stderr


@pytest.mark.nao
def test_act_and_describe_with_a_bundle(tiny_bundle, tmp_path):
    import json

    import numpy as np

    bundle = str(tiny_bundle[1])
    res = rprae("act", "push red fast", "--bundle", bundle, "--plot", str(tmp_path / "act.png"))
    assert res.returncode == 0, res.stderr
    assert "'push red fast' in scene (red, yellow):" in res.stdout and "push -> push" in res.stdout
    assert (tmp_path / "act.png").stat().st_size > 1000
    res = rprae("act", "shove reddish speedily", "--bundle", bundle, "--scene", "green,red", "--json")
    out = json.loads(res.stdout)
    assert out["steps"] == len(out["joints"]) and [g["word"] for g in out["grounding"]] == ["shove", "reddish", "speedily"]
    np.save(tmp_path / "a.npy", np.array(out["joints"]))
    res = rprae("describe", str(tmp_path / "a.npy"), "--bundle", bundle, "--scene", "green,red")
    assert res.returncode == 0 and len(res.stdout.split()) <= 4


def test_act_errors_are_one_line(tmp_path):
    res = rprae("act", "push red fast", "--bundle", str(tmp_path))
    assert res.returncode == 2 and "manifest.json is missing" in res.stderr and "Traceback" not in res.stderr
    res = rprae("act", "push red fast", "--bundle", str(tmp_path), "--scene", "red")
    assert res.returncode == 2 and "a scene is LEFT,RIGHT cube colors" in res.stderr


def test_describe_names_a_missing_or_unreadable_file(tmp_path):
    res = rprae("describe", str(tmp_path / "none.txt"))
    assert res.returncode == 2 and "no trajectory file" in res.stderr
    (tmp_path / "bad.txt").write_text("1 2\n3\n")
    res = rprae("describe", str(tmp_path / "bad.txt"))
    assert res.returncode == 2 and "not a T x 10 trajectory" in res.stderr
