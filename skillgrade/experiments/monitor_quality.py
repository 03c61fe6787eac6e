"""How well the emergence monitors find what the simulator recorded (precision and recall).

A detected event is a true positive when the ground truth holds an event of the same kind in the
same iteration whose x range overlaps it (ranges widened by ``tolerance_m``, a tool length by
default: the camera sees the result, the simulator the cause). Ground-truth events no detection
matched are misses. Ground-truth events of one kind and pass whose x ranges overlap are one event:
the simulator may record one collapse under two causes (the face that failed, the inflow it made). Only ground truth that overlaps the desired profile's span (``desired_span_m``
of the summary) is scored: the monitors see the measured profile, and nothing outside it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

KINDS = ("collapse", "accumulation_shift")


@dataclass(frozen=True)
class Score:
    kind: str
    true_positives: int
    false_positives: int
    false_negatives: int

    @property
    def precision(self) -> float | None:
        found = self.true_positives + self.false_positives
        return self.true_positives / found if found else None

    @property
    def recall(self) -> float | None:
        real = self.true_positives + self.false_negatives
        return self.true_positives / real if real else None


def _range(event: dict[str, Any]) -> tuple[float, float]:
    if "x_range_m" in event:
        a, b = event["x_range_m"]
    else:
        a, b = event["x_min_m"], event["x_max_m"]
    return min(a, b), max(a, b)


def _overlap(a: tuple[float, float], b: tuple[float, float], tolerance_m: float) -> bool:
    return a[0] - tolerance_m <= b[1] and b[0] - tolerance_m <= a[1]


def _merged(events: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """``events`` (one kind) with those of one iteration whose x ranges overlap joined into one."""
    merged: list[dict[str, Any]] = []
    for iteration, (a, b) in sorted((e.get("iteration"), _range(e)) for e in events):
        last = merged[-1] if merged else None
        if last is not None and last["iteration"] == iteration and a <= last["x_max_m"]:
            last["x_max_m"] = max(last["x_max_m"], b)
        else:
            merged.append({"iteration": iteration, "x_min_m": a, "x_max_m": b})
    return merged


def score_run(detected: list[dict], truth: list[dict], kind: str, tolerance_m: float,
              span_m: tuple[float, float] | None = None) -> Score:
    found = [e for e in detected if e["kind"] == kind]
    real = _merged([e for e in truth if e.get("kind") == kind
                    and (span_m is None or _overlap(_range(e), span_m, 0.0))])
    matched_real: set[int] = set()
    tp = 0
    for event in found:
        hit = next((i for i, t in enumerate(real) if t.get("iteration") == event["iteration"]
                    and _overlap(_range(event), _range(t), tolerance_m)), None)
        if hit is not None:
            tp += 1
            matched_real.add(hit)
    return Score(kind, tp, len(found) - tp, len(real) - len(matched_real))


def monitor_quality(summaries: list[dict[str, Any]], tolerance_m: float = 0.10) -> list[Score]:
    """Precision and recall per kind over all ``summaries``."""
    scores = []
    for kind in KINDS:
        runs = [score_run(s.get("detected_events", []), s.get("ground_truth_events", []), kind, tolerance_m,
                          s.get("desired_span_m"))
                for s in summaries]
        scores.append(Score(kind, sum(r.true_positives for r in runs), sum(r.false_positives for r in runs),
                            sum(r.false_negatives for r in runs)))
    return scores


def markdown(scores: list[Score]) -> str:
    def pct(v: float | None) -> str:
        return "-" if v is None else f"{v:.0%}"

    lines = ["| effect | detected and real | false alarms | missed | precision | recall |", "|---|---|---|---|---|---|"]
    for s in scores:
        lines.append(f"| {s.kind} | {s.true_positives} | {s.false_positives} | {s.false_negatives} | "
                     f"{pct(s.precision)} | {pct(s.recall)} |")
    return "\n".join(lines) + "\n"
