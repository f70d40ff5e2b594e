"""rprae_rt.nao: finding and reading the real NAO recordings."""

from __future__ import annotations

from collections import Counter

import numpy as np
import pytest

from rprae_rt import nao

pytestmark = pytest.mark.nao


def test_all_432_recordings_six_sessions_of_72_patterns(nao_behaviors):
    assert len(nao_behaviors) == 432
    assert Counter(r.session for r in nao_behaviors) == {s: 72 for s in ("171107", "180110", "180117", "180118", "180119", "180124")}
    assert Counter(r.pattern for r in nao_behaviors) == {p: 6 for p in range(72)}
    assert {r.pattern for r in nao_behaviors if r.split == "test"} == {2, 6, 9, 14, 17, 25, 31, 33, 34, 38, 40, 41, 42, 43, 44, 45, 48, 58}
    assert all(r.joints.shape[1] == 10 and np.isfinite(r.joints).all() for r in nao_behaviors)


def test_only_the_labelled_arm_moves(nao_behaviors):
    for r in nao_behaviors:
        moved = np.ptp(r.joints, axis=0)
        left, right = moved[:5].max(), moved[5:].max()
        arm = nao.movement(r.pattern)[1]
        assert (left > right) == (arm == "left"), (r.session, r.pattern)


def test_movement_agrees_with_the_language_files(nao_data):
    # language rows: <BOS/EOS> verb color adverb <BOS/EOS>; columns 0-2 verbs, 6 slowly, 7 fast
    for split in nao.SPLITS:
        for f in sorted((nao_data / f"language_{split}").glob("*/target*.txt")):
            onehot = np.loadtxt(f)
            verb, _, speed = nao.movement(int(f.stem[len("target"):]))
            assert nao.VERBS[onehot[1].argmax()] == verb, f
            assert ("slowly", "fast")[onehot[3].argmax() - 6] == speed, f


def test_root_accepts_the_folder_or_its_parent(nao_data):
    assert nao.find_root(nao_data) == nao_data
    assert nao.find_root(nao_data.parent) == nao_data


def test_missing_data_names_the_path(tmp_path, monkeypatch):
    with pytest.raises(FileNotFoundError, match=str(tmp_path)):
        nao.find_root(tmp_path)
    monkeypatch.delenv(nao.DATA_ENV, raising=False)
    with pytest.raises(FileNotFoundError, match="RPRAE_DATA"):
        nao.find_root()


def test_movement_labels():
    assert nao.movement(0) == ("push", "left", "slowly")
    assert nao.movement(40) == ("pull", "right", "fast")
    with pytest.raises(ValueError, match="0..71, got 72"):
        nao.movement(72)


def test_malformed_file_names_the_file(tmp_path):
    session = tmp_path / "behavior_train" / "171107"
    session.mkdir(parents=True)
    (session / "target000000.txt").write_text("0.1 " * 9 + "0.2\n" + "0.3 " * 9 + "nan\n")
    with pytest.raises(ValueError, match="target000000.txt: contains NaN"):
        nao.behaviors(tmp_path)
    (session / "target000000.txt").write_text("0.1 0.2\n0.3\n")
    with pytest.raises(ValueError, match="target000000.txt: not a numeric matrix"):
        nao.behaviors(tmp_path)


@pytest.mark.parametrize(
    "name, text, message",
    [
        ("target000001.txt", "", "target000001.txt: must be a T x 10 matrix of joint angles with T >= 1, got 0 x"),
        ("target000001.txt", "0.1 0.2 0.3\n", "target000001.txt: must be a T x 10 matrix .* got 1 x 3"),
        ("targetX.txt", "0.1 " * 10, "targetX.txt: not a recording's name: target<pattern>.txt with pattern 0..71"),
        ("target000099.txt", "0.1 " * 10, "target000099.txt: not a recording's name"),
    ],
)
def test_a_file_that_is_not_a_recording_is_named(tmp_path, name, text, message):
    session = tmp_path / "behavior_train" / "171107"
    session.mkdir(parents=True)
    (tmp_path / "behavior_test").mkdir()
    (session / name).write_text(text)
    with pytest.raises(ValueError, match=message):
        nao.behaviors(tmp_path)
