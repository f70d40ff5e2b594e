"""The rPRAE paper's own values of Tables III-VI (Toyoda et al., RA-L 2021), as printed.

`paper_tables.json` beside this module is the workplace's ``shared/paper/tables.json`` (a test keeps them
equal where both exist). Percentages are read as fractions and the splits and models named as our
evaluation names them (``train`` / ``test``, ``rprae`` / ``prae``), so that a report compares like with like.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Any

FILE = Path(__file__).with_name("paper_tables.json")
SPLITS = {"train": "training_actions", "test": "test_actions"}
MODELS = {"rprae": "rPRAE", "prae": "PRAE"}
N_UNSEEN = ("0", "1", "2", "3")
PATTERNS = {"train": 54, "test": 18}  # action patterns per split; the robot's Table VI is one trial of each


@dataclass(frozen=True)
class Tables:
    experiment1: dict[str, float]  # split -> Table III's success (fraction; the paper's rPRAE)
    dtw: dict[str, dict[str, dict[str, tuple[float, float]]]]  # split -> model -> unseen words -> (mean, sd)
    speed: dict[str, dict[str, dict[str, float]]]  # split -> model -> unseen words -> Table V (fraction)
    achievement: dict[str, dict[str, dict[str, float]]]  # split -> model -> column -> Table VI (fraction)
    columns: tuple[str, ...]  # Table VI's: none, verb, adj, adv, verb+adj, adj+adv, adv+verb, verb+adj+adv
    source: str


@cache
def tables(path: Path = FILE) -> Tables:
    raw: dict[str, Any] = json.loads(path.read_text())
    columns = tuple(raw["table_VI_task_achievement_percent"]["columns"])

    def per_split(table: dict[str, Any], cell: Any) -> dict[str, dict[str, Any]]:
        return {s: {m: cell(table[key][name]) for m, name in MODELS.items()} for s, key in SPLITS.items()}

    return Tables(
        experiment1={s: raw["table_III_description_success_percent"][key] / 100 for s, key in SPLITS.items()},
        dtw=per_split(raw["table_IV_dtw"], lambda row: {n: (float(row[n][0]), float(row[n][1])) for n in N_UNSEEN}),
        speed=per_split(raw["table_V_speed_success_percent"], lambda row: {n: row[n] / 100 for n in N_UNSEEN}),
        achievement=per_split(
            raw["table_VI_task_achievement_percent"],
            lambda row: {c: v / 100 for c, v in zip(columns, row, strict=True)},
        ),
        columns=columns,
        source=str(raw["source"]),
    )
