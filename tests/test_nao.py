"""rprae_rt.nao: finding and reading the NAO recordings, and refusing malformed ones with the file named."""

from __future__ import annotations

from collections import Counter

import numpy as np
import pytest

from rprae_rt import nao

import fake_nao


@pytest.mark.nao
@pytest.mark.nao
def test_all_432_recordings_six_sessions_of_72_patterns(nao_behaviors):
    assert len(nao_behaviors) == 432
    assert Counter(r.session for r in nao_behaviors) == {
        s: 72 for s in ("171107", "180110", "180117", "180118", "180119", "180124")
    }
    assert Counter(r.pattern for r in nao_behaviors) == {p: 6 for p in range(72)}
    assert {r.pattern for r in nao_behaviors if r.split == "test"} == {
        2,
        6,
        9,
        14,
        17,
        25,
        31,
        33,
        34,
        38,
        40,
        41,
        42,
        43,
        44,
        45,
        48,
        58,
    }
    assert all(r.joints.shape[1] == 10 and np.isfinite(r.joints).all() for r in nao_behaviors)


@pytest.mark.nao
def test_only_the_labelled_arm_moves(nao_behaviors):
    for r in nao_behaviors:
        moved = np.ptp(r.joints, axis=0)
        left, right = moved[:5].max(), moved[5:].max()
        arm = nao.movement(r.pattern)[1]
        assert (left > right) == (arm == "left"), (r.session, r.pattern)


@pytest.mark.nao
def test_movement_agrees_with_the_language_files(nao_data):
    # language rows: <BOS/EOS> verb color adverb <BOS/EOS>; columns 0-2 verbs, 6 slowly, 7 fast
    for split in nao.SPLITS:
        for f in sorted((nao_data / f"language_{split}").glob("*/target*.txt")):
            onehot = np.loadtxt(f)
            verb, _, speed = nao.movement(int(f.stem[len("target") :]))
            assert nao.VERBS[onehot[1].argmax()] == verb, f
            assert ("slowly", "fast")[onehot[3].argmax() - 6] == speed, f


@pytest.mark.nao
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


def test_arrangement_of_a_pattern_is_its_block_of_six_within_a_speed():
    assert [nao.arrangement_of(p) for p in (0, 5, 6, 35, 36, 41, 42, 71)] == [0, 0, 1, 5, 0, 0, 1, 5]
    assert nao.ARRANGEMENTS[nao.arrangement_of(9)] == ("green", "red")  # the data card's arrangement 1
    with pytest.raises(ValueError, match="0..71, got -1"):
        nao.arrangement_of(-1)


@pytest.fixture(scope="module")
def recordings(nao_data):
    return nao.load(nao_data)


@pytest.mark.nao
class TestRealData:
    def test_432_sequences_54_and_18_patterns_per_session(self, recordings):
        assert len(recordings) == 432
        per = Counter((s.session, s.split) for s in recordings)
        assert set(per.values()) == {54, 18} and len(per) == 12

    def test_shapes_and_labels(self, recordings):
        for s in recordings:
            assert s.joints.dtype == np.float32 and s.joints.shape[1] == 10
            assert s.image.shape == (10,)
            assert (len(s.joints) <= 30) == (s.speed == "fast")
        first = recordings[0]
        assert (first.pattern, first.groups, first.arm, (first.left_color, first.right_color)) == (
            0,
            ("push", "red", "slowly"),
            "left",
            ("red", "yellow"),
        )

    def test_image_is_the_first_vision_row(self, recordings, nao_data):
        s = recordings[10]
        vision = np.loadtxt(nao_data / f"vision_{s.split}" / s.session / f"target{s.pattern:06d}.txt")
        np.testing.assert_allclose(s.image, vision[0], rtol=1e-6)

    def test_every_pattern_describes_the_cube_on_the_moving_arms_side(self, recordings):
        # each color is named by 24 patterns: 6 arrangements x 2 arms x 2 speeds, 12 of them carry it on the moving side
        assert Counter(s.color for s in recordings) == {"red": 144, "green": 144, "yellow": 144}


class TestGeneratedData:
    def test_reads_a_generated_dataset(self, tmp_path):
        seqs = nao.load(fake_nao.write(tmp_path))
        assert [(s.split, s.session, s.pattern) for s in seqs[:5]] == [
            ("train", "171107", 0),
            ("train", "171107", 1),
            ("train", "180110", 0),
            ("train", "180110", 1),
            ("test", "171107", 2),
        ]
        assert {s.groups for s in seqs if s.pattern == 40} == {("pull", "yellow", "fast")}

    def _broken(self, tmp_path, modality, text=None, remove=False):
        root = fake_nao.write(tmp_path)
        f = root / f"{modality}_train" / "171107" / "target000001.txt"
        if remove:
            f.unlink()
        else:
            f.write_text(text)
        return root, f

    @pytest.mark.parametrize(
        "modality, text, message",
        [
            ("behavior", "0 0 0\n0 0 0\n", "3 columns, expected 10"),
            ("behavior", "", "empty"),
            (
                "behavior",
                " ".join(["0"] * 10) + "\n" + " ".join(["0"] * 9) + "\n",
                "not a numeric matrix with rows of equal length",
            ),
            (
                "vision",
                "\n".join([" ".join(["0"] * 10)] * 36 + [" ".join(["nan"] * 10)]) + "\n",
                "nan at row 36, column 0",
            ),
            ("vision", " ".join(["0"] * 10) + "\n", "1 rows but the behavior file has 37"),
            ("language", "\n".join([" ".join(["0"] * 9)] * 5) + "\n", "row 0 is not one-hot"),
            ("language", "\n".join(["0 0 0 0 0 0 0 0 0.5"] * 5) + "\n", "row 0 is not one-hot"),
            ("language", "\n".join(["0 0 0 0 0 0 0 0 1"] * 4) + "\n", "4 rows, expected 5"),
            ("language", "\n".join(["0 0 0 0 0 0 0 0 1"] * 5) + "\n", "row 1 is '<BOS/EOS>', expected one of"),
        ],
    )
    def test_malformed_file_is_named(self, tmp_path, modality, text, message):
        root, f = self._broken(tmp_path, modality, text)
        with pytest.raises(nao.DataError, match=message) as e:
            nao.load(root)
        assert str(f) in str(e.value)

    def test_missing_modality_file_is_named(self, tmp_path):
        root, f = self._broken(tmp_path, "vision", remove=True)
        with pytest.raises(nao.DataError, match="missing") as e:
            nao.load(root)
        assert str(f) in str(e.value)

    def test_description_that_contradicts_the_pattern(self, tmp_path):
        root = fake_nao.write(tmp_path)
        f = root / "language_train" / "171107" / "target000001.txt"
        np.savetxt(f, fake_nao.language(0))  # pattern 0 pushes; pattern 1 pulls
        with pytest.raises(
            nao.DataError, match=r"describes \('push', 'red', 'slowly'\) but pattern 1 is \('pull', 'red', 'slowly'\)"
        ):
            nao.load(root)


@pytest.mark.parametrize(
    "name, message",
    [
        ("targetX.txt", r"targetX.txt: the file name is not target<pattern 0..71>.txt"),
        ("target000099.txt", r"target000099.txt: the file name is not target<pattern 0..71>.txt"),
    ],
)
def test_a_file_that_is_not_a_recording_is_named(tmp_path, name, message):
    root = fake_nao.write(tmp_path)
    (root / "behavior_train" / "171107" / name).write_text("0.1 " * 10)
    with pytest.raises(nao.DataError, match=message):
        nao.load(root)


def test_both_splits_are_required(tmp_path):
    (tmp_path / "behavior_train").mkdir()
    with pytest.raises(
        nao.DataError, match="behavior_test: missing .the PRAE layout has behavior_train/ and behavior_test/."
    ):
        nao.load(tmp_path)
