"""rprae reproduce --backend ray: on a real local Ray, the process pool's report; a killed worker's run is retried
and resumed; a worker without the driver's filesystem sends its run back."""

from __future__ import annotations

import fcntl
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from reproductions import tiny_reproduction
from rprae_rt import cli
from rprae_train.reproduction import plan, ray_cluster


def evaluation(out: Path, run: str) -> dict:
    """A run's evaluation without its training time, which no two trainings share."""
    result = json.loads((out / "runs" / run / "evaluation.json").read_text())
    del result["train_seconds"]
    return result


def tables(out: Path) -> str:
    return (out / "report.md").read_text().split("## Targets", 1)[1].split("## Runs", 1)[0]


def runs(out: Path) -> list[str]:
    return sorted(p.name for p in (out / "runs").iterdir())


def test_ray_tasks_give_the_process_pools_report(reproduction, nao_data, tmp_path):
    out = tmp_path / "ray"
    assert cli.main(tiny_reproduction(nao_data, out, 2, "--backend", "ray")) == 0
    assert runs(out) == runs(reproduction)
    for run in runs(out):
        assert evaluation(out, run) == evaluation(reproduction, run)
    assert tables(out) == tables(reproduction)
    report = (out / "report.md").read_text()
    assert "each a Ray task on a Ray started with 2 CPUs" in report and "--jobs 2 --backend ray`" in report
    assert not list(out.glob(".ray-driver-*"))  # the driver's token goes with it


def test_runs_evaluated_already_are_not_sent_to_the_cluster(reproduction, nao_data, tmp_path, monkeypatch):
    """As when a reproduction is continued from the evaluations kept in the repository: nothing to train."""
    import shutil

    import ray

    for run in runs(reproduction):
        (tmp_path / "runs" / run).mkdir(parents=True)
        shutil.copy(reproduction / "runs" / run / "evaluation.json", tmp_path / "runs" / run)
    monkeypatch.setattr(ray, "init", lambda *a, **k: pytest.fail("a Ray was started with nothing to run"))
    settings = plan.Settings(nao_data, tmp_path, "tiny")
    specs = plan.plan(["glove-6b-50d"], [4], "glove-6b-50d")
    done = ray_cluster.run_all(specs, settings, [], None, 1, progress=False)
    assert sorted(done) == runs(reproduction) == sorted(s.name for s in specs)


def _task_processes() -> list[int]:
    """The pids of Ray workers running a reproduction task (Ray titles them ray::<function>)."""
    pids = []
    for proc in Path("/proc").iterdir():
        try:
            if proc.name.isdigit() and (proc / "cmdline").read_bytes().startswith(b"ray::execute_anywhere"):
                pids.append(int(proc.name))
        except OSError:
            continue
    return pids


def _trained(run: Path) -> bool:
    """The run's training is over (its final checkpoint written, its lock released) and its evaluation is not."""
    log = run / "log.jsonl"
    if not log.is_file() or len(log.read_text().splitlines()) < 20 or (run / "evaluation.json").exists():
        return False
    with open(run / "train.lock", "a") as f:
        try:
            fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            return False
        fcntl.flock(f, fcntl.LOCK_UN)
    return True


def test_a_run_whose_worker_is_killed_is_retried_and_resumed(reproduction, nao_data, tmp_path):
    """SIGKILL of the worker once the first run has trained, while it evaluates: the retried task resumes from
    the final checkpoint (nothing trained again) and the reproduction completes with the same evaluations.
    (The tiny preset trains in a fraction of a second; a kill inside training and the resume that follows
    are test_train_training's.)"""
    out = tmp_path / "ray"
    args = tiny_reproduction(nao_data, out, 1, "--backend", "ray", "--ablation", "none")
    driver = subprocess.Popen([sys.executable, "-m", "rprae_rt.cli", *args], stderr=subprocess.PIPE, text=True)
    try:
        killed = _kill_the_worker_once_trained(driver, out)
        _, err = driver.communicate(timeout=600)  # the retried task starts a fresh worker: slow on a loaded machine
    finally:  # a failed test must not leave its driver running into the next one
        if driver.poll() is None:
            driver.kill()
            driver.communicate()
    assert killed is not None, "the reproduction ended before a worker could be killed"
    assert driver.returncode == 0, err
    log = [json.loads(line)["iteration"] for line in (killed / "log.jsonl").read_text().splitlines()]
    assert log == list(range(1, 21))  # resumed at its final checkpoint: not one iteration trained again
    for run in runs(out):
        assert evaluation(out, run) == evaluation(reproduction, run)


def _kill_the_worker_once_trained(driver: subprocess.Popen[str], out: Path) -> Path | None:
    deadline = time.monotonic() + 240
    while driver.poll() is None:
        assert time.monotonic() < deadline, "no run reached its evaluation in 240 s"
        trained = [run for run in out.glob("runs/*") if _trained(run)]
        workers = _task_processes()
        if trained and len(workers) == 1:  # one CPU: the one task running is that run's
            os.kill(workers[0], signal.SIGKILL)
            return trained[0]
        time.sleep(0.05)
    return None


def test_a_worker_without_the_drivers_filesystem_trains_in_its_scratch_and_sends_the_run_back(
    reproduction, nao_data, tmp_path
):
    from rprae_rt import nao, neighbour_prior

    spec = plan.RunSpec("prae", "alternate", "glove-6b-50d", 4)
    prior = neighbour_prior.parse("verb=0.75/0.05", "by hand")
    settings = plan.Settings(nao_data, tmp_path / "out", "tiny", neighbour_prior=prior)
    driver = ray_cluster.Driver.of(settings.out)  # its token file is never written: as on another machine
    result, files = ray_cluster.execute_anywhere(spec, settings, driver, nao.load(nao_data), scratch=tmp_path / "node")
    assert files is not None and set(files) == set(ray_cluster.RUN_FILES)
    assert (tmp_path / "node" / driver.key / "runs" / spec.name / "checkpoint.pt").is_file()
    assert not settings.out.exists()
    ray_cluster.land(files, settings.folder(spec))
    assert evaluation(settings.out, spec.name) == evaluation(reproduction, spec.name)
    assert (settings.folder(spec) / plan.EVALUATION_PRIOR).is_file()  # the evaluation through the prior came too
    returned = json.loads(json.dumps(result))  # as the driver's json sees it: tuples are lists
    assert {k: v for k, v in returned.items() if k != "train_seconds"} == evaluation(reproduction, spec.name)


def test_the_backend_arguments_are_checked(nao_data, tmp_path, capsys):
    base = tiny_reproduction(nao_data, tmp_path, 1)
    assert cli.main([*base, "--backend", "slurm"]) == 2
    assert "--backend is processes or ray, got 'slurm'" in capsys.readouterr().err
    assert cli.main([*base, "--address", "auto"]) == 2
    assert "--address is the Ray cluster to run on: it needs --backend ray" in capsys.readouterr().err
