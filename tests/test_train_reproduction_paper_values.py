"""rprae_train.reproduction.paper_values: the paper's Tables III-VI as our evaluation names them."""

from __future__ import annotations

import json

import pytest

from rprae_train.reproduction import paper_values

from conftest import REPO


def test_the_packaged_tables_are_the_workplaces_copy():
    shared = REPO.parent / "shared" / "paper" / "tables.json"
    if not shared.is_file():
        pytest.skip(f"no {shared} to compare with")
    assert json.loads(paper_values.FILE.read_text()) == json.loads(shared.read_text())


def test_the_tables_read_as_fractions_by_split_and_model():
    t = paper_values.tables()
    assert t.experiment1 == {"train": 1.0, "test": pytest.approx(0.9889)}
    assert t.dtw["train"]["rprae"]["0"] == (3.131, 0.35587) and t.dtw["test"]["prae"]["3"] == (60.74, 6.2617)
    assert t.speed["test"]["rprae"]["3"] == pytest.approx(0.9333)
    assert t.columns == ("none", "verb", "adj", "adv", "verb+adj", "adj+adv", "adv+verb", "verb+adj+adv")
    assert t.achievement["test"]["rprae"]["none"] == pytest.approx(0.9444) and t.achievement["train"]["prae"][
        "verb+adj+adv"
    ] == pytest.approx(0.3148)
