"""rprae_train.reproduction.plan: the runs of a reproduction and where their files are."""

from __future__ import annotations

import json

from rprae_train.reproduction import plan
from rprae_train.reproduction.plan import RunSpec


def test_plan_is_rprae_and_prae_per_embeddings_and_fold_plus_the_ablation():
    runs = plan.plan(["a", "b"], [1, 2], ablation="a")
    assert len(runs) == 2 * 2 * 2 + 2
    assert RunSpec("rprae", "joint", "a", 2, ablation=True) in runs and RunSpec("prae", "alternate", "b", 1) in runs
    assert len({r.name for r in runs}) == len(runs)
    assert plan.plan(["a"], [3], ablation=None) == [
        RunSpec("rprae", "alternate", "a", 3),
        RunSpec("prae", "alternate", "a", 3),
    ]


def test_rprae_trains_with_its_presets_schedule_and_the_ablation_with_the_other():
    runs = plan.plan(["a"], [1], ablation="a", schedule="joint")
    assert runs == [
        RunSpec("rprae", "joint", "a", 1),
        RunSpec("prae", "alternate", "a", 1),
        RunSpec("rprae", "alternate", "a", 1, ablation=True),
    ]
    assert [r.name for r in runs] == ["rprae-a-fold1-seed0", "prae-a-fold1-seed0", "rprae-alternate-a-fold1-seed0"]
    assert plan.plan(["a"], [1], ablation="a")[-1].name == "rprae-joint-a-fold1-seed0"


def test_seeds_repeat_the_plan_in_runs_of_their_own():
    runs = plan.plan(["a"], [1, 2], ablation="a", seeds=(0, 7))
    assert len(runs) == 2 * len(plan.plan(["a"], [1, 2], ablation="a"))
    assert {r.seed for r in runs} == {0, 7} and len({r.name for r in runs}) == len(runs)
    assert RunSpec("prae", "alternate", "a", 2, 7).name == "prae-a-fold2-seed7"


def test_iterations_reads_the_last_whole_line_of_a_log(tmp_path):
    log = tmp_path / "log.jsonl"
    assert plan.iterations(log) == 0
    log.write_text("".join(json.dumps({"iteration": i, "seconds": 0.1}) + "\n" for i in range(1, 200)) + '{"itera')
    assert plan.iterations(log) == 199


def test_progress_counts_an_evaluated_run_whole_and_the_others_by_their_logs(tmp_path):
    settings = plan.Settings(tmp_path, tmp_path / "out")
    evaluated, training, unstarted = (RunSpec("prae", "alternate", "a", k, 0) for k in (1, 2, 3))
    settings.folder(evaluated).mkdir(parents=True)
    (settings.folder(evaluated) / plan.EVALUATION).write_text("{}")  # no log: reused from another folder
    settings.folder(training).mkdir(parents=True)
    (settings.folder(training) / plan.LOG).write_text(json.dumps({"iteration": 30, "seconds": 0.1}) + "\n")
    assert plan.reached(settings, [evaluated, training, unstarted], per_run=100) == 100 + 30 + 0
    assert plan.reached(settings, [training], per_run=20) == 20  # at most a run's iterations


def test_each_report_of_a_folder_has_its_own_figures(tmp_path):
    assert plan.Settings(tmp_path, tmp_path / "out").figures == tmp_path / "out" / "figures"
    assert plan.Settings(tmp_path, tmp_path / "out", report="seeds.md").figures == tmp_path / "out" / "figures-seeds"
