"""rprae_train.data: reading the NAO recordings, and refusing malformed ones with the file named."""

from __future__ import annotations

from collections import Counter

import numpy as np
import pytest

import fake_nao
from rprae_train import data


@pytest.fixture(scope="module")
def sequences(nao_data):
    return data.load(nao_data)


@pytest.mark.nao
class TestRealData:
    def test_432_sequences_54_and_18_patterns_per_session(self, sequences):
        assert len(sequences) == 432
        per = Counter((s.session, s.split) for s in sequences)
        assert set(per.values()) == {54, 18} and len(per) == 12

    def test_shapes_and_labels(self, sequences):
        for s in sequences:
            assert s.joints.dtype == np.float32 and s.joints.shape[1] == 10
            assert s.image.shape == (10,)
            assert (len(s.joints) <= 30) == (s.speed == "fast")
        first = sequences[0]
        assert (first.pattern, first.groups, first.arm, (first.left_color, first.right_color)) == (0, ("push", "red", "slowly"), "left", ("red", "yellow"))

    def test_image_is_the_first_vision_row(self, sequences, nao_data):
        s = sequences[10]
        vision = np.loadtxt(nao_data / f"vision_{s.split}" / s.session / f"target{s.pattern:06d}.txt")
        np.testing.assert_allclose(s.image, vision[0], rtol=1e-6)

    def test_every_pattern_describes_the_cube_on_the_moving_arms_side(self, sequences):
        # each color is named by 24 patterns: 6 arrangements x 2 arms x 2 speeds, of which 12 carry it on the moving side
        assert Counter(s.color for s in sequences) == {"red": 144, "green": 144, "yellow": 144}


class TestGeneratedData:
    def test_reads_a_generated_dataset(self, tmp_path):
        seqs = data.load(fake_nao.write(tmp_path))
        assert [(s.split, s.session, s.pattern) for s in seqs[:5]] == [
            ("train", "171107", 0), ("train", "171107", 1), ("train", "180110", 0), ("train", "180110", 1), ("test", "171107", 2)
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
            ("behavior", " ".join(["0"] * 10) + "\n" + " ".join(["0"] * 9) + "\n", "not a numeric matrix with rows of equal length"),
            ("vision", "\n".join([" ".join(["0"] * 10)] * 36 + [" ".join(["nan"] * 10)]) + "\n", "nan at row 36, column 0"),
            ("vision", " ".join(["0"] * 10) + "\n", "1 rows but the behavior file has 37"),
            ("language", "\n".join([" ".join(["0"] * 9)] * 5) + "\n", "row 0 is not one-hot"),
            ("language", "\n".join(["0 0 0 0 0 0 0 0 0.5"] * 5) + "\n", "row 0 is not one-hot"),
            ("language", "\n".join(["0 0 0 0 0 0 0 0 1"] * 4) + "\n", "4 rows, expected 5"),
            ("language", "\n".join(["0 0 0 0 0 0 0 0 1"] * 5) + "\n", "row 1 is '<BOS/EOS>', expected one of"),
        ],
    )
    def test_malformed_file_is_named(self, tmp_path, modality, text, message):
        root, f = self._broken(tmp_path, modality, text)
        with pytest.raises(data.DataError, match=message) as e:
            data.load(root)
        assert str(f) in str(e.value)

    def test_missing_modality_file_is_named(self, tmp_path):
        root, f = self._broken(tmp_path, "vision", remove=True)
        with pytest.raises(data.DataError, match="missing") as e:
            data.load(root)
        assert str(f) in str(e.value)

    def test_description_that_contradicts_the_pattern(self, tmp_path):
        root = fake_nao.write(tmp_path)
        f = root / "language_train" / "171107" / "target000001.txt"
        np.savetxt(f, fake_nao.language(0))  # pattern 0 pushes; pattern 1 pulls
        with pytest.raises(data.DataError, match=r"describes \('push', 'red', 'slowly'\) but pattern 1 is \('pull', 'red', 'slowly'\)"):
            data.load(root)
