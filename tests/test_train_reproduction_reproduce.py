"""rprae reproduce: a short end-to-end reproduction on the real data writes a complete report, and resumes."""

from __future__ import annotations

import json
import shutil
from dataclasses import replace
from pathlib import Path

import pytest

from reproductions import tiny_reproduction
from rprae_rt import cli
from rprae_train.data.synonym_table import word_set
from rprae_train.reproduction import plan

SECTIONS = (
    "## The paper's numbers",
    "## Protocol",
    "## Targets",
    "## Reenactment",
    "## Table III",
    "## Table IV",
    "## Table V",
    "## Table VI",
    "## Test actions with seen words, by pattern",
    "## The still arm",
    "## Which pre-trained embeddings",
    "## Per run",
    "## Per held-out word",
    "## Through the neighbour prior",
    "## With the lexicon (beyond the paper)",
    "## Figures",
    "## Runs",
)


def test_report_has_every_table_figure_and_run(reproduction):
    report = (reproduction / "report.md").read_text()
    positions = [report.index(s) for s in SECTIONS]
    assert positions == sorted(positions)
    for label in ("rPRAE, glove-6b-50d", "PRAE, glove-6b-50d", "rPRAE, joint schedule (ablation), glove-6b-50d"):
        assert f"| {label} |" in report
    for figure in ("cosine", "pca", "trajectories"):
        assert (reproduction / "figures" / f"{figure}.png").stat().st_size > 10_000
        assert f"](figures/{figure}.png)" in report
    for word in ("tardily", "rapidly", "amber", "jostle"):  # word set 4
        assert f"| {word} | 4 |" in report
    assert "nan" not in report.lower()
    assert "'embed_dim': 50" not in report  # the input size is the embeddings', stated beside them, not the preset's


def test_every_table_puts_the_papers_values_beside_ours(reproduction):
    report = (reproduction / "report.md").read_text()
    table4 = report.split("## Table IV", 1)[1].split("## Table V", 1)[0]
    assert "| rPRAE, *paper* | 3.13 ± 0.36 | 24.29 ± 7.24 | 40.68 ± 12.46 | 56.76 ± 16.04 |" in table4
    assert "| PRAE, *paper* | 17.17 ± 3.54 | 34.97 ± 3.75 | 49.46 ± 5.52 | 60.74 ± 6.26 |" in table4
    ours = next(line for line in table4.splitlines() if line.startswith("| rPRAE, glove-6b-50d |"))
    mean, delta = ours.split("|")[2].replace("±", " ").replace("(", " ").replace(")", " ").split()[::2]
    assert float(delta) == pytest.approx(
        float(mean) - 3.131, abs=0.011
    )  # ours minus the paper's, training actions, 0 unseen
    assert "| rPRAE, *paper* | 100.0 | 98.9 |" in report.split("## Table III", 1)[1]
    table6 = report.split("## Table VI", 1)[1]
    assert "| model | none | verb | adj | adv | verb+adj | adj+adv | adv+verb | verb+adj+adv |" in table6
    assert "| rPRAE, *paper* | 94.4 | 83.3 | 55.6 | 94.4 | 55.6 | 50.0 | 83.3 | 55.6 |" in table6
    gain = table6.split("rPRAE's gain over PRAE", 1)[1]
    assert "| rPRAE − PRAE, *paper* | +5.5 | +11.1 | +27.8 | +5.5 | +27.8 | +22.2 | +22.2 | +27.8 |" in gain
    assert "| rPRAE − PRAE, glove-6b-50d |" in gain  # PRAE ran with GloVe too
    targets = report.split("## Targets", 1)[1].split("\n## ", 1)[0]
    assert "DTW at most 3.13 (the paper's rPRAE)" in targets and "at least 98.89%" in targets
    assert targets.count("**met**") + targets.count("**not met**") == 8  # 8 targets for rPRAE with PRAE beside it
    # the paper's Table IV read with the data's distances: (41.8 - 16.35) / (41.8 - 3.13)
    assert "words (DTW 16.35) comes to 66% right movements, where its robot achieved 94.4%" in targets


def test_report_names_the_exact_command(reproduction):
    report = (reproduction / "report.md").read_text()
    command = report.split("Written by `", 1)[1].split("`", 1)[0]
    assert (
        "--preset tiny --folds 4 --embeddings glove-6b-50d --ablation glove-6b-50d --seeds 0 --neighbour-prior none "
        "--no-lexicon --jobs 2" in command
    )
    assert command.startswith("rprae reproduce --data ") and f"--out {reproduction} " in command
    from rprae_rt import cli

    args = cli.parser().parse_args(command.split()[1:])  # what the defaults would add is spelled out
    assert (args.seeds, args.neighbour_prior, args.lexicon) == ("0", "none", False)


def test_evaluations_match_rprae_evaluate(reproduction, nao_data):
    from rprae_rt import nao
    from rprae_train.evaluation import experiments

    folder = reproduction / "runs" / "rprae-glove-6b-50d-fold4-seed0"
    stored = json.loads((folder / "evaluation.json").read_text())
    again = json.loads(json.dumps(experiments.checkpoint_report(folder / "checkpoint.pt", nao.load(nao_data))))
    assert stored["summary"] == again["summary"] and stored["run"]["fold"] == 4 and stored["run"]["iteration"] == 20


def test_render_formats_stored_results_and_reads_no_data_or_checkpoint(reproduction, tmp_path):
    from rprae_train.evaluation import evaluation_json
    from rprae_train.reproduction import report
    from rprae_train.reproduction.plan import Settings, plan

    runs = plan(["glove-6b-50d"], [4], "glove-6b-50d")
    done = {
        r.name: evaluation_json.check(
            json.loads((reproduction / "runs" / r.name / "evaluation.json").read_text()), r.name
        )
        for r in runs
    }
    settings = Settings(tmp_path / "no data", tmp_path / "nowhere", "tiny")
    distances = {"same pattern": 1.0, "other speed": 2.0, "other": 3.0}
    text = report.render(report.Context(settings, runs, done, {}, 2, 60.0, distances))
    assert "the mean DTW between recordings is 1.00 for the same pattern" in text and "| rPRAE, glove-6b-50d |" in text
    assert not (tmp_path / "nowhere").exists()
    assert "Per seed" not in text
    seed1 = [replace(r, seed=1) for r in runs]
    again = {**done, **{r.name: done[r.name.replace("seed1", "seed0")] for r in seed1}}
    two_seeds = [*runs, *seed1]
    text = report.render(report.Context(settings, two_seeds, again, {}, 2, 60.0, distances))
    per_seed = text.split("Per seed, means over its folds:", 1)[1]
    assert "| rPRAE, glove-6b-50d | 0 | 1 |" in per_seed and "| rPRAE, glove-6b-50d | 1 | 1 |" in per_seed


def test_the_per_word_table_names_what_a_lost_verb_was_acted_as(reproduction, tmp_path):
    from rprae_train.evaluation import evaluation_json
    from rprae_train.reproduction import report
    from rprae_train.reproduction.plan import Settings, plan

    runs = plan(["glove-6b-50d"], [4], "glove-6b-50d")
    done = {
        r.name: evaluation_json.check(
            json.loads((reproduction / "runs" / r.name / "evaluation.json").read_text()), r.name
        )
        for r in runs
    }
    rprae = runs[0].name
    done[rprae] = json.loads(json.dumps(done[rprae]))
    words = done[rprae]["test_by_unseen_word"]
    words["yank"]["acted_as"] = {"push": 0.75, "pull": 0.25, "slide": 0.0}  # a pull verb acted as a push
    words["jostle"]["acted_as"] = {"push": 0.5, "pull": 0.25, "slide": 0.25}  # a push verb acted right
    distances = {"same pattern": 1.0, "other speed": 2.0, "other": 3.0}
    table = report.render(report.Context(Settings(tmp_path, tmp_path, "tiny"), runs, done, {}, 2, 60.0, distances))
    header, *rows = [
        line
        for line in table.split("## Per held-out word", 1)[1].split("\n## ")[0].splitlines()
        if line.startswith("| ")
    ]
    column = header.split(" | ").index("rPRAE, glove-6b-50d")
    cell = {r.split(" | ")[0].strip("| "): r.split(" | ")[column] for r in rows}
    assert cell["yank"].endswith(", as push 75%")
    assert ", as" not in cell["jostle"] and ", as" not in cell["amber"]  # a colour's actions are every verb
    del words["yank"]["acted_as"]  # an evaluation written before acted_as: nothing said
    table = report.render(report.Context(Settings(tmp_path, tmp_path, "tiny"), runs, done, {}, 2, 60.0, distances))
    assert ", as push 75%" not in table


def test_the_report_names_runs_trained_on_different_tables_of_the_same_embeddings(reproduction, tmp_path):
    from rprae_train.evaluation import evaluation_json
    from rprae_train.reproduction import report
    from rprae_train.reproduction.plan import Settings, plan

    runs = plan(["glove-6b-50d"], [4], "glove-6b-50d")
    done = {
        r.name: evaluation_json.check(
            json.loads((reproduction / "runs" / r.name / "evaluation.json").read_text()), r.name
        )
        for r in runs
    }
    distances = {"same pattern": 1.0, "other speed": 2.0, "other": 3.0}
    context = report.Context(Settings(tmp_path, tmp_path, "tiny"), runs, done, {}, 2, 60.0, distances)
    assert "trained on different tables" not in report.render(context)
    other = runs[0].name
    done[other] = json.loads(json.dumps(done[other]))
    done[other]["run"]["embeddings"]["sha256"] = "f" * 64
    text = report.render(context)
    assert "**the runs were trained on different tables**" in text
    assert f"  - `ffffffffffffffff…`: {other}" in text


def tiny_report_context(reproduction, tmp_path):
    """The tiny reproduction's fold-4 runs, their evaluations (mutable: the report reads them when rendered)
    and a report context over them."""
    from rprae_train.evaluation import evaluation_json
    from rprae_train.reproduction import report
    from rprae_train.reproduction.plan import Settings, plan

    runs = plan(["glove-6b-50d"], [4], "glove-6b-50d")
    done = {
        r.name: evaluation_json.check(
            json.loads((reproduction / "runs" / r.name / "evaluation.json").read_text()), r.name
        )
        for r in runs
    }
    distances = {"same pattern": 1.0, "other speed": 2.0, "other": 3.0}
    context = report.Context(Settings(tmp_path, tmp_path, "tiny"), runs, done, {}, 2, 60.0, distances)
    return runs, done, context


def test_the_report_names_the_runs_whose_retrofit_layer_collapsed(reproduction, tmp_path):
    from rprae_train.reproduction import report

    runs, done, context = tiny_report_context(reproduction, tmp_path)
    assert all(done[r.name]["collapsed"] == {} for r in runs if r.model == "prae")  # it has no retrofit layer
    rprae = [r.name for r in runs if r.model == "rprae"]
    for name in rprae:  # the tiny runs are barely trained: their groups lie on one point
        assert {"adjective", "adverb"} <= set(done[name]["collapsed"])
        done[name]["collapsed"] = {}
    assert f"of the {len(rprae)} rPRAE runs measured: none." in report.render(context)
    done[rprae[0]]["collapsed"] = {"adjective": [0.98, 0.97]}
    assert f"**{rprae[0]}** (adjectives 0.98 within, 0.97 between)" in report.render(context)
    for d in done.values():
        del d["collapsed"]  # as evaluations written before the field
    assert "Collapsed retrofit layers: not measured" in report.render(context)


def test_a_reproduction_names_its_collapsed_runs_on_stderr_too(capsys):
    from rprae_train.reproduction.reproduce import warn_collapsed

    warn_collapsed({"rprae-a": {"collapsed": {"adjective": [0.98, 0.97]}}, "rprae-b": {"collapsed": {}}, "prae-c": {}})
    err = capsys.readouterr().err
    assert "warning: run rprae-a:" in err and "adjectives 0.98 within, 0.97 between" in err
    assert "rprae-b" not in err and "prae-c" not in err


def test_an_evaluation_without_a_field_the_report_reads_is_refused():
    from rprae_train.evaluation import evaluation_json

    with pytest.raises(ValueError, match="run.json: evaluation lacks summary"):
        evaluation_json.check({"run": {}}, "run.json")
    with pytest.raises(
        ValueError, match=r"summary\['train'\] must hold dtw, speed, proxy and still for 0-3 unseen words"
    ):
        evaluation_json.check(
            {k: {} for k in evaluation_json.RunResult.__annotations__} | {"summary": {"train": {"dtw": {0: 1.0}}}}, "r"
        )


def test_a_neighbour_prior_evaluates_every_run_again_through_it_once(reproduction, nao_data, tmp_path):
    out = tmp_path / "out"
    shutil.copytree(reproduction, out)
    logs = {p: p.read_text() for p in out.glob("runs/*/log.jsonl")}
    args = tiny_reproduction(nao_data, out, 1, "--neighbour-prior", "verb=0.75/0.05")
    assert "Not measured: `rprae reproduce --neighbour-prior" in (out / "report.md").read_text()
    assert cli.main(args) == 0
    assert {p: p.read_text() for p in out.glob("runs/*/log.jsonl")} == logs  # nothing trained again
    drawn = {p.parent.name: json.loads(p.read_text()) for p in out.glob("runs/*/evaluation-neighbour-prior.json")}
    assert len(drawn) == 3 and set(drawn) == {p.parent.name for p in out.glob("runs/*/evaluation.json")}
    for name, d in drawn.items():
        plain = json.loads((out / "runs" / name / "evaluation.json").read_text())
        assert d["neighbour_prior"]["parts"] == {"verb": {"share": 0.75, "temperature": 0.05}}
        assert "neighbour_prior" not in plain
        test, plain_test = d["by_parts_of_speech"]["test"], plain["by_parts_of_speech"]["test"]
        assert test["adj"] == plain_test["adj"] and test["adv"] == plain_test["adv"]  # only verbs are drawn
    report = (out / "report.md").read_text()
    section = report.split("## Through the neighbour prior", 1)[1].split("\n## ", 1)[0]
    assert "The prior verb=0.75/0.05" in section and "(3 of 3;" in section and "| rPRAE, glove-6b-50d | 1 |" in section
    assert "Table VI's target over the same rPRAE runs:" in section
    for how in ("as trained", "through the prior"):
        assert f"- `glove-6b-50d, {how}`: the proxy at or above Table VI's rPRAE (the robot) in every column" in section
    assert "--neighbour-prior verb=0.75/0.05" in report  # the command that writes this report

    written = {p: p.stat().st_mtime_ns for p in out.glob("runs/*/evaluation-neighbour-prior.json")}
    assert cli.main(args) == 0
    assert {p: p.stat().st_mtime_ns for p in written} == written  # read, not evaluated again
    assert cli.main(tiny_reproduction(nao_data, out, 1, "--neighbour-prior", "verb=0.5/0.05")) == 0
    assert all(json.loads(p.read_text())["neighbour_prior"]["parts"]["verb"]["share"] == 0.5 for p in written)


def test_an_interrupted_reproduction_resumes_without_retraining(reproduction, nao_data):
    run = reproduction / "runs" / "prae-glove-6b-50d-fold4-seed0"
    log_before = (run / "log.jsonl").read_text()
    (run / "evaluation.json").unlink()  # as if killed after training, before its evaluation
    (reproduction / "report.md").unlink()
    args = tiny_reproduction(nao_data, reproduction, jobs=1)
    assert cli.main(args) == 0
    assert (run / "log.jsonl").read_text() == log_before
    assert (run / "evaluation.json").is_file() and (reproduction / "report.md").is_file()


def test_runs_evaluated_already_are_read_by_the_driver_and_only_the_others_go_to_workers(
    reproduction, nao_data, tmp_path, monkeypatch
):
    import contextlib
    from concurrent.futures import Future

    from rprae_train.reproduction import reproduce

    out = tmp_path / "out"
    shutil.copytree(reproduction, out)
    (out / "runs" / "prae-glove-6b-50d-fold4-seed0" / "evaluation.json").unlink()
    submitted = []

    class InProcess:
        def submit(self, fn, spec, settings):
            submitted.append(spec.name)
            f: Future = Future()
            f.set_result(fn(spec, settings))
            return f

    monkeypatch.setattr(reproduce, "worker_pool", lambda jobs: contextlib.nullcontext(InProcess()))
    settings = plan.Settings(nao_data, out, "tiny")
    specs = plan.plan(["glove-6b-50d"], [4], "glove-6b-50d")
    done = reproduce.run_all(specs, settings, jobs=2, progress=False)
    assert submitted == ["prae-glove-6b-50d-fold4-seed0"] and set(done) == {s.name for s in specs}
    evaluated = out / "runs" / "prae-glove-6b-50d-fold4-seed0" / "evaluation.json"
    assert json.loads(json.dumps(done["prae-glove-6b-50d-fold4-seed0"])) == json.loads(evaluated.read_text())


def test_a_folder_of_evaluations_alone_continues_the_reproduction(reproduction, nao_data, tmp_path):
    """As the repository keeps docs/reproduction/: each run's evaluation.json and the figures, no checkpoints."""
    kept = tmp_path / "kept"
    for evaluation in (reproduction / "runs").glob("*/evaluation.json"):
        (kept / "runs" / evaluation.parent.name).mkdir(parents=True)
        shutil.copy(evaluation, kept / "runs" / evaluation.parent.name)
    shutil.copytree(reproduction / "figures", kept / "figures")
    assert cli.main(tiny_reproduction(nao_data, kept, jobs=1)) == 0
    assert not list(kept.glob("runs/*/*.pt")) and not list(kept.glob("runs/*/log.jsonl"))  # nothing trained again

    def tables(report: Path) -> str:
        return report.read_text().split("## Targets", 1)[1].split("## Runs", 1)[0]

    assert tables(kept / "report.md") == tables(reproduction / "report.md")
    assert "](figures/trajectories.png)" in tables(kept / "report.md")
    assert cli.main([*tiny_reproduction(nao_data, kept, jobs=1), "--report", "other.md"]) == 0
    figures = (kept / "other.md").read_text().split("## Figures", 1)[1]
    assert "None: they are drawn from the checkpoint of `runs/rprae-" in figures and "not in this folder" in figures


def test_an_evaluation_trained_under_another_recipe_is_refused(reproduction, nao_data, tmp_path):
    from rprae_train.reproduction import runs

    spec = plan.RunSpec("prae", "alternate", "glove-6b-50d", 4)
    evaluation = json.loads((reproduction / "runs" / spec.name / "evaluation.json").read_text())
    evaluation["run"]["train_config"]["iterations"] = 10
    folder = tmp_path / "runs" / spec.name
    folder.mkdir(parents=True)
    (folder / "evaluation.json").write_text(json.dumps(evaluation))
    with pytest.raises(
        ValueError, match=r"trained under another recipe \(train_config.iterations 10, this plan's 20\)"
    ):
        runs.execute(spec, plan.Settings(nao_data, tmp_path, "tiny"))


def test_an_evaluation_of_the_same_recipe_under_another_preset_name_is_kept(
    reproduction, nao_data, tmp_path, monkeypatch
):
    """A PRAE run of `tiny` is one of a `tiny` with a warm-up (n_ini) too: PRAE has no retrofit layer to warm up
    for. The rPRAE run is not."""
    from dataclasses import replace

    from rprae_train import config
    from rprae_train.reproduction import runs

    tiny = config.PRESETS["tiny"]
    warm = replace(tiny, name="tiny-warm", train=replace(tiny.train, n_ini=7))
    monkeypatch.setitem(config.PRESETS, "tiny-warm", warm)
    settings = plan.Settings(nao_data, tmp_path, "tiny-warm")
    prae, rprae = (plan.RunSpec(m, "alternate", "glove-6b-50d", 4) for m in ("prae", "rprae"))
    for spec in (prae, rprae):
        folder = tmp_path / "runs" / spec.name
        folder.mkdir(parents=True)
        shutil.copy(reproduction / "runs" / spec.name / "evaluation.json", folder)
    assert runs.execute(prae, settings)["run"]["preset"] == "tiny"
    with pytest.raises(ValueError, match=r"another recipe \(train_config.n_ini 1, this plan's 7\)"):
        runs.execute(rprae, settings)


def test_a_worker_ends_when_the_reproduction_that_started_it_is_killed(tmp_path):
    """So that it does not train on beside the reproduction that resumes its run."""
    import signal
    import subprocess
    import sys
    import time

    driver = subprocess.Popen(
        [
            sys.executable,
            "-c",
            "import multiprocessing, os, time\n"
            "from concurrent.futures import ProcessPoolExecutor\n"
            "from rprae_train.reproduction.reproduce import exit_with_parent\n"
            "if __name__ == '__main__':\n"
            "    pool = ProcessPoolExecutor(1, mp_context=multiprocessing.get_context('spawn'), "
            "initializer=exit_with_parent)\n"
            "    print(pool.submit(os.getpid).result(), flush=True)\n"
            "    pool.submit(time.sleep, 600)\n"
            "    time.sleep(600)\n",
        ],
        stdout=subprocess.PIPE,
        text=True,
    )
    worker = int(driver.stdout.readline())
    driver.send_signal(signal.SIGKILL)
    driver.communicate()
    deadline = time.monotonic() + 30
    while Path(f"/proc/{worker}").exists() and "zombie" not in Path(f"/proc/{worker}/status").read_text():
        assert time.monotonic() < deadline, "the worker outlived its reproduction by 30 s"
        time.sleep(0.1)


def test_ctrl_c_of_the_reproduction_alone_ends_its_workers_at_once():
    """kill -INT of the driver (not of its process group): leaving the pool must not wait for the runs to end."""
    import signal
    import subprocess
    import sys
    import time

    driver = subprocess.Popen(
        [
            sys.executable,
            "-c",
            "import os, signal, time\n"
            "from rprae_train.reproduction.reproduce import worker_pool\n"
            "if __name__ == '__main__':\n"
            "    signal.signal(signal.SIGINT, signal.default_int_handler)  # a background job's shell ignores SIGINT\n"
            "    with worker_pool(1) as pool:\n"
            "        print(pool.submit(os.getpid).result(), flush=True)\n"
            "        pool.submit(time.sleep, 600).result()\n",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        worker = int(driver.stdout.readline())
        time.sleep(0.5)  # the worker is in time.sleep(600)
        driver.send_signal(signal.SIGINT)
        _, err = driver.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        raise AssertionError("the driver waited for its worker's run") from None
    finally:
        driver.kill()
    assert "KeyboardInterrupt" in err
    deadline = time.monotonic() + 30
    while Path(f"/proc/{worker}").exists() and "zombie" not in Path(f"/proc/{worker}/status").read_text():
        assert time.monotonic() < deadline, "the worker outlived its reproduction by 30 s"
        time.sleep(0.1)


def test_bad_arguments_are_named(nao_data, tmp_path, capsys):
    base = ["reproduce", "--data", str(nao_data), "--out", str(tmp_path)]
    assert cli.main([*base, "--folds", "0,6"]) == 2
    assert "--folds takes comma-separated folds 1..5" in capsys.readouterr().err
    assert cli.main([*base, "--preset", "huge"]) == 2
    assert "unknown preset 'huge'" in capsys.readouterr().err
    assert cli.main([*base, "--folds", "a"]) == 2
    assert "--folds takes comma-separated folds 1..5, got 'a'" in capsys.readouterr().err
    for bad in ("0", "-1"):
        with pytest.raises(SystemExit) as exit_:
            cli.main([*base, "--jobs", bad])
        assert (
            exit_.value.code == 2
            and f"argument --jobs: must be a positive integer, got {bad}" in capsys.readouterr().err
        )
    assert cli.main([*base, "--seeds", "0,x"]) == 2
    assert "--seeds takes comma-separated integers" in capsys.readouterr().err
    assert cli.main([*base, "--report", "../r.md"]) == 2
    assert "--report is a file name" in capsys.readouterr().err
    assert cli.main([*base, "--device", "tpu"]) == 2
    assert "device must be cpu, cuda or cuda:N, got 'tpu'" in capsys.readouterr().err


def test_the_report_lists_what_the_runs_trained_under(reproduction, tmp_path):
    from rprae_train.reproduction import report
    from rprae_train.training import environment

    runs, done, context = tiny_report_context(reproduction, tmp_path)
    here = environment.describe(environment.extended([], 0, environment.current()))
    assert f"{here} ({len(runs)} runs)." in report.render(context)
    del done[runs[0].name]["environments"]  # as evaluations written before the field
    assert f"not recorded (1 run); {here} ({len(runs) - 1} runs)." in report.render(context)


def test_the_lexicon_evaluates_every_run_again_with_its_held_out_words_grounded(reproduction, nao_data, tmp_path):
    out = tmp_path / "out"
    shutil.copytree(reproduction, out)
    assert "Not measured: `rprae reproduce --lexicon`" in (out / "report.md").read_text()
    assert cli.main(tiny_reproduction(nao_data, out, 1, "--lexicon")) == 0
    grounded = {p.parent.name: json.loads(p.read_text()) for p in out.glob("runs/*/evaluation-lexicon.json")}
    assert len(grounded) == 3 and set(grounded) == {p.parent.name for p in out.glob("runs/*/evaluation.json")}
    for g in grounded.values():
        assert set(g["lexicon"]) == set(word_set(4))  # the plan's fold
    report = (out / "report.md").read_text()
    section = report.split("## With the lexicon (beyond the paper)", 1)[1].split("\n## ", 1)[0]
    assert "Table I overlaps the thesaurus" in section and "(3 of 3;" in section
    assert "| rPRAE, glove-6b-50d | 1 |" in section and "--lexicon" in report
    assert "| proxy 3 unseen | Exp. 1 |" in section and "Table VI's target over the same rPRAE runs" in section
    written = {p: p.stat().st_mtime_ns for p in out.glob("runs/*/evaluation-lexicon.json")}
    assert cli.main(tiny_reproduction(nao_data, out, 1, "--lexicon")) == 0
    assert {p: p.stat().st_mtime_ns for p in written} == written  # read, not evaluated again
