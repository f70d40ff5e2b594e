"""A report's Targets section: the action-fidelity issue's targets, judged on rPRAE's means over folds (and seeds)
for each embeddings, each met or not with the measured value; a target over many cells names the cells it missed,
each with its standard error over the runs and, for Table VI, how likely the robot's count is at our rate.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Collection, Sequence
from dataclasses import dataclass

from scipy.stats import binom

from rprae_train.evaluation.evaluation_json import N_UNSEEN, SPLIT_NAMES, Pick, at
from rprae_train.reproduction import paper_values

Values = Callable[[str, str, Pick], Sequence[float]]  # (model label, embeddings, pick): one value per run


@dataclass(frozen=True)
class Sample:
    """One result over the runs of a model; a run without the value (NaN: no such cases in its fold) is left out."""

    values: tuple[float, ...]

    @classmethod
    def of(cls, values: Sequence[float]) -> Sample:
        return cls(tuple(float(v) for v in values if v == v))

    @property
    def mean(self) -> float:
        return math.fsum(self.values) / len(self.values) if self.values else float("nan")

    @property
    def sd(self) -> float:
        """The sample standard deviation over the runs; 0 for one run, NaN for none."""
        n, m = len(self.values), self.mean
        if n < 2:
            return 0.0 if n == 1 else float("nan")
        return math.sqrt(math.fsum((v - m) ** 2 for v in self.values) / (n - 1))

    @property
    def se(self) -> float:
        """The standard error of the mean (sd / sqrt(runs)); NaN under two runs."""
        n = len(self.values)
        return self.sd / math.sqrt(n) if n > 1 else float("nan")


Ours = Callable[[Pick], Sample]  # a result over the runs of rPRAE with one embeddings


@dataclass(frozen=True)
class Cell:
    what: str
    ours: Sample
    bound: float
    lower: bool  # lower is better
    trials: int | None = None  # the paper's trials behind `bound` (Table VI: one per pattern), if known

    def met(self) -> bool:
        m = self.ours.mean
        return m <= self.bound if self.lower else m >= self.bound


def section(values: Values, rprae: Sequence[str], prae: Collection[str], other_distance: float | None) -> str:
    """`values`: a result's value in each run of a model; `rprae`: the embeddings rPRAE ran with, in plan order;
    `prae`: those PRAE ran with; `other_distance`: the data's mean DTW between recordings of another verb or arm
    (metrics.recording_distances), if known."""
    lines = []
    for e in rprae:

        def ours(pick: Pick, label: str = "rprae", e: str = e) -> Sample:
            return Sample.of(values(label, e, pick))

        lines += [_reenactment(e, ours), *(_seen(e, ours, split, words) for split, words in SPLIT_NAMES)]
        lines += [_table4(e, ours), _table5(e, ours), table6(e, ours), _experiment1(e, ours)]
        if e in prae:
            lines.append(_above_prae(e, ours))
    return (
        "## Targets (means over the runs; the bounds are the paper's rPRAE unless said)\n\n"
        "A missed cell gives our mean ± its standard error (SE) over the runs, and by how many SE it falls short: "
        "at 2 or more the miss is beyond the noise of our runs. The robot's Table VI is one trial per "
        f"pattern ({paper_values.PATTERNS['train']} training, {paper_values.PATTERNS['test']} test patterns): a "
        "missed cell of it also gives the robot's count and P, the binomial chance that as many trials at our "
        "rate achieve that count or more; where P is 0.05 or more, the robot's figure is within what its trials "
        "show at our rate.\n\n" + "\n".join(lines) + _consistency(values, rprae, other_distance)
    )


def _reenactment(e: str, ours: Ours) -> str:
    re = {k: ours(at("reenact", k)).mean for k in ("movement", "speed", "dtw")}
    ok = re["movement"] >= 0.995 and re["speed"] >= 1.0 and re["dtw"] <= 3.0
    return (
        f"- `{e}`: reenactment of all 432 recordings, verb and arm right at least 99.5%, "
        f"speed 100%, DTW at most 3: {_met(ok)} "
        f"({_apart(re['movement'], 0.995)[0]}, {_apart(re['speed'], 1.0)[0]}, {re['dtw']:.2f})."
    )


def _seen(e: str, ours: Ours, split: str, words: str) -> str:
    t = paper_values.tables()
    dtw, proxy = ours(at("summary", split, "dtw", "0")).mean, ours(at("summary", split, "proxy", "0")).mean
    dtw_max = t.dtw[split]["rprae"]["0"][0]
    proxy_min = 0.99 if split == "train" else t.achievement[split]["rprae"]["none"]
    return (
        f"- `{e}`: seen words, {words}: DTW at most {dtw_max:.2f} (the paper's rPRAE) "
        f"and the proxy at least {100 * proxy_min:.1f}%: "
        f"{_met(dtw <= dtw_max and proxy >= proxy_min)} (DTW {dtw:.2f}, proxy {100 * proxy:.1f}%)."
    )


def _table4(e: str, ours: Ours) -> str:
    t = paper_values.tables()
    cells = _unseen_cells(ours, "dtw", lambda split, n: t.dtw[split]["rprae"][n][0], lower=True, prefix="DTW ")
    return _bound_line(e, "with unseen words, DTW at or below the paper's rPRAE in every cell of Table IV", cells, DTW)


def _table5(e: str, ours: Ours) -> str:
    t = paper_values.tables()
    cells = _unseen_cells(ours, "speed", lambda split, n: t.speed[split]["rprae"][n], lower=False)
    return _bound_line(e, "speed success at or above Table V's rPRAE in every cell with unseen words", cells, RATE)


def _unseen_cells(
    ours: Ours, key: str, bound: Callable[[str, str], float], lower: bool, prefix: str = ""
) -> list[Cell]:
    """One cell per split and number of unseen words (1-3) of the summary's `key`, against `bound(split, n)`."""
    return [
        Cell(f"{prefix}{words} {n} unseen", ours(at("summary", split, key, n)), bound(split, n), lower)
        for split, words in SPLIT_NAMES
        for n in N_UNSEEN[1:]
    ]


def table6(e: str, ours: Ours) -> str:
    """The Table VI target's line for `e`, with `ours(pick)` a result over its runs."""
    t = paper_values.tables()
    cells = [
        Cell(
            f"{words} {c}",
            ours(at("by_parts_of_speech", split, c)),
            t.achievement[split]["rprae"][c],
            lower=False,
            trials=paper_values.PATTERNS[split],
        )
        for split, words in SPLIT_NAMES
        for c in t.columns
    ]
    return _bound_line(e, "the proxy at or above Table VI's rPRAE (the robot) in every column", cells, RATE)


def _experiment1(e: str, ours: Ours) -> str:
    bound = paper_values.tables().experiment1["test"]
    e1 = ours(at("summary", "test", "experiment1")).mean
    return f"- `{e}`: Experiment 1 on test actions at least {100 * bound:.2f}%: {_met(e1 >= bound)} ({100 * e1:.1f}%)."


def _above_prae(e: str, ours: Callable[..., Sample]) -> str:
    cells = [
        Cell(
            f"{words} {c}",
            ours(at("by_parts_of_speech", split, c)),
            ours(at("by_parts_of_speech", split, c), "prae").mean,
            lower=False,
        )
        for split, words in SPLIT_NAMES
        for c in paper_values.tables().columns[1:]
    ]
    return _bound_line(e, "rPRAE's proxy at or above PRAE's in every unseen-word column of Table VI", cells, RATE)


def _consistency(values: Values, rprae: Sequence[str], wrong: float | None) -> str:
    """What the paper's own Table IV says of its generated test actions, beside its robot's Table VI.

    A generated trajectory is about as far from its recording as a right movement is (the DTW with seen words on
    training actions) or as another verb or arm is (the data's distance): the mean DTW then gives the share of
    right movements. Our runs check the estimate against our proxy."""
    if not wrong:
        return ""
    t = paper_values.tables()

    def share(test: float, right: float) -> float:
        return (wrong - test) / (wrong - right)

    paper_share = share(t.dtw["test"]["rprae"]["0"][0], t.dtw["train"]["rprae"]["0"][0])
    ours = []
    for e in rprae:
        test, right, proxy = (
            Sample.of(values("rprae", e, at("summary", split, k, "0"))).mean
            for split, k in (("test", "dtw"), ("train", "dtw"), ("test", "proxy"))
        )
        if test == test:
            ours.append(f"`{e}` {100 * share(test, right):.0f}% (its proxy: {100 * proxy:.1f}%)")
    three = t.dtw["train"]["rprae"]["3"][0]
    return (
        "\n\nReading the robot's numbers beside the paper's own DTW: with the DTW of a right movement taken as "
        "the one with seen words on training actions, and that of another verb or arm as the data's "
        f"{wrong:.2f}, a mean DTW gives the share of right movements. The paper's rPRAE on test actions with seen "
        f"words (DTW {t.dtw['test']['rprae']['0'][0]:.2f}) comes to {100 * paper_share:.0f}% right movements, "
        f"where its robot achieved {100 * t.achievement['test']['rprae']['none']:.1f}% (one trial per pattern); "
        f"the same estimate for ours: {'; '.join(ours) or 'no runs'}. On training actions with three unseen words "
        f"the paper's DTW is {three:.2f}, farther than another verb or arm is, where its robot achieved "
        f"{100 * t.achievement['train']['rprae']['verb+adj+adv']:.1f}%. The robot's trials "
        "and the DTW over every description do not measure the same thing; the proxy is of the second kind."
    )


def _bound_line(e: str, what: str, cells: list[Cell], unit: Unit) -> str:
    """A target over many cells: met when every cell is within its bound; else the cells that are not."""
    missed = [c for c in cells if not c.met()]
    if not missed:
        return f"- `{e}`: {what}: {_met(True)} (all {len(cells)} cells)."
    listed = "; ".join(_missed(c, unit) for c in missed)
    return f"- `{e}`: {what}: {_met(False)} ({len(cells) - len(missed)} of {len(cells)} cells; missed: {listed})."


def _missed(c: Cell, unit: Unit) -> str:
    ours, bound = unit.pair(c.ours.mean, c.bound)
    se = c.ours.se
    spread = "" if se != se else f" ± {unit.spread(se)}"
    short = f", {abs(c.ours.mean - c.bound) / se:.1f} SE short" if se > 0 else ""  # NaN > 0 is False
    said = f"{c.what} {ours}{spread} vs {bound}{short}"
    if c.trials is None or c.ours.mean != c.ours.mean:
        return said
    count = round(c.bound * c.trials)
    p = float(binom.sf(count - 1, c.trials, c.ours.mean))
    return f"{said} (the robot's {count} of {c.trials}: P {p:.2f})"


def _dtw(ours: float, bound: float) -> tuple[str, str]:
    return f"{ours:.2f}", f"{bound:.2f}"


def _apart(ours: float, bound: float) -> tuple[str, str]:
    """Both rates in percent with the fewest decimals (1 to 3) at which they differ, so that a rate that misses
    its bound does not read as the bound (a reenactment speed of 99.95% is not "100.0%")."""
    for digits in (1, 2, 3):
        shown = f"{100 * ours:.{digits}f}%", f"{100 * bound:.{digits}f}%"
        if shown[0] != shown[1]:
            break
    return shown


def _met(ok: bool) -> str:
    return "**met**" if ok else "**not met**"


@dataclass(frozen=True)
class Unit:
    """How a target's values are shown: ours and the bound side by side, and a standard error."""

    pair: Callable[[float, float], tuple[str, str]]
    spread: Callable[[float], str]


RATE = Unit(_apart, lambda se: f"{100 * se:.1f}")
DTW = Unit(_dtw, lambda se: f"{se:.2f}")
