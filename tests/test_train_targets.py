"""The Targets section judges each of the issue's targets on the means it is given, and names what it missed."""

from __future__ import annotations

from rprae_train import paper, targets
from rprae_train.results import RunResult


def paper_like(better: float) -> RunResult:
    """A run whose every number is the paper's rPRAE's, `better` further on the good side (rates capped at 1)."""
    t = paper.tables()

    def rate(v: float) -> float:
        return min(1.0, v + better)

    split = {
        s: {
            "experiment1": rate(t.experiment1[s]),
            "dtw": {n: t.dtw[s]["rprae"][n][0] - 10 * better for n in "0123"},
            "speed": {"0": 1.0, **{n: rate(t.speed[s]["rprae"][n]) for n in "123"}},
            "proxy": {"0": 1.0, "1": 0.9, "2": 0.8, "3": 0.7},
        }
        for s in ("train", "test")
    }
    pos = {s: {c: rate(t.achievement[s]["rprae"][c]) for c in t.columns} for s in ("train", "test")}
    reenact = {"movement": 1.0, "speed": 1.0, "dtw": 3.0 - better}
    return {"summary": split, "by_parts_of_speech": pos, "reenact": reenact}  # type: ignore[return-value]


def judged(runs: dict[str, RunResult], prae: set[str] = frozenset()) -> str:
    def mean(label: str, embeddings: str, pick) -> float:
        return pick(runs[label]) if label in runs else float("nan")

    return targets.section(mean, ["minilm-l6-v2"], prae, None)


def test_every_target_is_met_by_a_run_on_the_good_side_of_each_bound():
    said = judged({"rprae": paper_like(0.01)})
    assert said.count("**met**") == 7 and "**not met**" not in said
    assert "rPRAE's proxy at or above PRAE's" not in said  # no PRAE ran with these embeddings


def test_a_target_over_many_cells_names_every_cell_it_missed():
    run = paper_like(0.01)
    run["by_parts_of_speech"]["test"]["verb"] = 0.5
    said = judged({"rprae": run})
    line = next(x for x in said.splitlines() if "Table VI's rPRAE" in x)
    assert "**not met** (15 of 16 cells; missed: test actions verb 50.0% vs 83.3%)" in line


def test_rprae_is_judged_against_prae_in_every_unseen_word_column():
    rprae, prae = paper_like(0.01), paper_like(0.01)
    prae["by_parts_of_speech"]["train"]["adj"] = rprae["by_parts_of_speech"]["train"]["adj"] + 0.1
    said = judged({"rprae": rprae, "prae": prae}, {"minilm-l6-v2"})
    line = next(x for x in said.splitlines() if "rPRAE's proxy at or above PRAE's" in x)
    assert "**not met** (13 of 14 cells; missed: training actions adj" in line


def test_a_missing_value_is_not_met():
    run = paper_like(0.01)
    run["reenact"]["dtw"] = float("nan")
    assert "DTW at most 3: **not met**" in judged({"rprae": run})


def test_a_rate_that_misses_its_bound_does_not_read_as_the_bound():
    run = paper_like(0.01)
    run["reenact"]["speed"] = 1 - 3 / (15 * 432)
    assert "DTW at most 3: **not met** (100.0%, 99.95%," in judged({"rprae": run})
    run = paper_like(0.01)
    run["summary"]["test"]["speed"]["1"] = 0.9775  # the paper's 97.78
    assert "missed: test actions 1 unseen 97.75% vs 97.78%)" in judged({"rprae": run})
