"""The demo's training stages: the demo dataset and its model, the small paired set and its baseline model,
and the report of both (grouped cross-validation)."""
from __future__ import annotations

import json
import shutil
from pathlib import Path

from .settings import DEMO_PAIRS, DEMO_SPEC, DEMO_TRAINING, PAIRS_SPEC
from .stages import Stages


def fresh_dataset(spec, data: Path) -> dict:
    """Generate ``data`` from ``spec`` anew (an earlier run's file and parts removed); the generator's summary."""
    from ..generate.run import generate

    if data.exists():
        data.unlink()
    shutil.rmtree(data.with_name(data.name + ".parts"), ignore_errors=True)
    return generate(str(spec), str(data))


def train_demo(out: Path, stages: Stages):
    """The demo dataset (``out/train.parquet``) and the model trained on it (``out/demo.clamp-model``):
    (model, model path, {"generate": the generator's summary})."""
    from ..model import train
    from ..model.persistence import save_model

    stages.start(f"generating the demo dataset ({DEMO_SPEC.name})")
    gen = fresh_dataset(DEMO_SPEC, out / "train.parquet")
    stages.done()
    stages.start("training (one family, 3-fold cross-validation grouped by assembly, conformal calibration)")
    model = train([str(out / "train.parquet")], **DEMO_TRAINING)
    model_path = out / "demo.clamp-model"
    save_model(model, model_path)
    stages.done()
    return model, model_path, {"generate": gen}


def demo_pairs_spec(text: str, source: Path = PAIRS_SPEC) -> str:
    """``text`` (the paired spec ``source``) with the demo's settings :data:`~.settings.DEMO_PAIRS`;
    RuntimeError naming the file and the line when one is missing (the bundled spec changed under the demo:
    a bug of the package, not of the user's input)."""
    for old, new in DEMO_PAIRS.items():
        if old not in text:
            raise RuntimeError(f"{source}: no line {old!r} to set for the demo's paired set")
        text = text.replace(old, new)
    return text


def train_demo_baseline(out: Path, stages: Stages):
    """The small paired set and the baseline model trained on it (saved as ``out/demo.clamp-baseline``):
    (baseline model, pairs, its path, the generator's summary)."""
    from ..model.baseline_data import load_pairs
    from ..model.baseline_file import save_baseline_model
    from ..model.train import train_baseline

    stages.start(f"generating the paired set ({PAIRS_SPEC.name} at 120 pairs) and training the baseline model")
    (out / "pairs.toml").write_text(demo_pairs_spec(PAIRS_SPEC.read_text()))
    gen = fresh_dataset(out / "pairs.toml", out / "pairs.parquet")
    pairs = load_pairs(out / "pairs.parquet")
    baseline = train_baseline(pairs, n_splits=DEMO_TRAINING["n_splits"])
    path = save_baseline_model(baseline, out / "demo.clamp-baseline", info=baseline.info)
    stages.done()
    return baseline, pairs, path, gen


def demo_report(out: Path, model, baseline, pairs, stages: Stages) -> dict:
    """The report of both modes in ``out/report`` (its first confusion matrix copied to ``out``); its metrics."""
    from ..training_report.baseline_report import BaselinePairs
    from ..training_report.report import write_report

    stages.start("report (grouped cross-validation of both modes, the baseline mode beside its ceilings)")
    write_report(model, out / "report", importance_repeats=1, pairs=BaselinePairs(baseline, pairs))
    stages.done()
    for png in sorted((out / "report").glob("confusion_*.png"))[:1]:
        shutil.copy(png, out / "confusion_matrix.png")
    return json.loads((out / "report" / "metrics.json").read_text())
