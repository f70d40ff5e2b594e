"""The Targets section judges each of the issue's targets on the means it is given, and names what it missed."""

from __future__ import annotations

from rprae_train.evaluation.evaluation_json import RunResult
from rprae_train.reproduction import paper_values, report_targets


def paper_like(better: float) -> RunResult:
    """A run whose every number is the paper's rPRAE's, `better` further on the good side (rates capped at 1)."""
    t = paper_values.tables()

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


def judged(runs: dict[str, RunResult | list[RunResult]], prae: set[str] = frozenset()) -> str:
    """The section over one run or several of each model label."""

    def values(label: str, embeddings: str, pick) -> list[float]:
        got = runs.get(label, [])
        return [pick(r) for r in (got if isinstance(got, list) else [got])]

    return report_targets.section(values, ["minilm-l6-v2"], prae, None)


def test_every_target_is_met_by_a_run_on_the_good_side_of_each_bound():
    said = judged({"rprae": paper_like(0.01)})
    assert said.count("**met**") == 7 and "**not met**" not in said
    assert "rPRAE's proxy at or above PRAE's" not in said  # no PRAE ran with these embeddings


def test_a_target_over_many_cells_names_every_cell_it_missed():
    run = paper_like(0.01)
    run["by_parts_of_speech"]["test"]["verb"] = 0.5
    said = judged({"rprae": run})
    line = next(x for x in said.splitlines() if "Table VI's rPRAE" in x)
    assert (
        "**not met** (15 of 16 cells; missed: test actions verb 50.0% vs 83.3% (the robot's 15 of 18: P 0.00))" in line
    )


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


def test_a_missed_cell_gives_its_standard_error_over_the_runs_and_how_many_it_falls_short():
    runs = [paper_like(0.01) for _ in range(4)]
    for run, v in zip(runs, (0.95, 0.96, 0.97, 0.98), strict=True):
        run["summary"]["test"]["speed"]["1"] = v
    said = judged({"rprae": runs})
    assert (
        "missed: test actions 1 unseen 96.5% ± 0.6 vs 97.8%, 2.0 SE short)" in said
    )  # sd 1.29 over 4 runs, (97.78 - 96.5) / 0.645


def test_a_missed_table6_cell_says_how_likely_the_robots_trials_are_at_our_rate():
    run = paper_like(0.01)
    run["by_parts_of_speech"]["test"]["verb"] = 0.8  # the robot: 15 of 18 = 83.3%
    run["by_parts_of_speech"]["train"]["adv"] = 0.9  # the robot: 54 of 54
    line = next(x for x in judged({"rprae": run}).splitlines() if "Table VI's rPRAE" in x)
    assert "test actions verb 80.0% vs 83.3% (the robot's 15 of 18: P 0.50)" in line  # P(X >= 15), X ~ B(18, 0.8)
    assert "training actions adv 90.0% vs 100.0% (the robot's 54 of 54: P 0.00)" in line  # 0.9 ** 54


def test_the_robots_table6_is_a_whole_count_of_one_trial_per_pattern():
    t = paper_values.tables()
    for split, patterns in paper_values.PATTERNS.items():
        for model in ("rprae", "prae"):
            for v in t.achievement[split][model].values():
                assert abs(v * patterns - round(v * patterns)) < 0.01, (split, model, v)
