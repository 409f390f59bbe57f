"""The whole demo: :func:`run_demo` runs the stages in order and leaves the pictures and the summary."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from .backbone import backbone_stage
from .recordings import baseline_predictions, recordings_and_predictions
from .rig_stage import rig_protocol_stage
from .stages import Stages
from .summary import baseline_summary, write_summary
from .training import demo_report, train_demo, train_demo_baseline


@dataclass
class DemoResult:
    """What the demo found: the summary's markdown, the baseline section's lines, the rig-protocol rows,
    and the wall time (s)."""

    text: str
    baseline_lines: list[str]
    rig_rows: list[dict]
    seconds: float

    @property
    def all_runs_finished(self) -> bool:
        """Every rig-protocol sweep ran to its end (none stopped by an escape or an FMU error)."""
        return all(r["status"] == "ok" for r in self.rig_rows)


def run_demo(out: Path, say: Callable[[str], None] = lambda line: None) -> DemoResult:
    """Run every stage (see :mod:`classifier.demo`) with its outputs in ``out`` (created); ``say`` gets one
    line as each stage starts."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..fmu import ClampPipe, fmu_path

    out.mkdir(parents=True, exist_ok=True)
    stages = Stages(say)
    stages.start("building / locating the ClampPipe FMU")
    path = fmu_path(2)
    stages.done()
    with ClampPipe(2, path) as fmu:
        rows = rig_protocol_stage(fmu, out, stages, plt)
        backbone = backbone_stage(fmu, out, stages, plt)
    model, model_path, training = train_demo(out, stages)
    baseline, pairs, baseline_path, training["generate_pairs"] = train_demo_baseline(out, stages)
    training["metrics"] = demo_report(out, model, baseline, pairs, stages)
    predictions = recordings_and_predictions(out, model_path, stages)
    baseline_results = baseline_predictions(out, baseline_path, stages)
    text = write_summary(out, rows, backbone, training, predictions, baseline_results, stages)
    return DemoResult(text, baseline_summary(baseline_results, training["metrics"]), rows, stages.elapsed())
