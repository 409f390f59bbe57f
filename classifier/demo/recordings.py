"""The demo's recording stages: sample rig recordings (CSV) through the FMU and their answers, from the
single-session model and against a clamp's own baseline."""
from __future__ import annotations

from pathlib import Path

from ..fmu_enums import Spring
from .settings import BASELINE_CLAMP, TORQUES
from .stages import Stages


def baseline_command(model: Path, baseline_files, today_files) -> str:
    """The ``clamp predict`` line that answers ``today_files`` against ``baseline_files`` with ``model``."""
    return (f"clamp predict --baseline-model {model} --baseline {' '.join(map(str, baseline_files))} -- "
            f"{' '.join(map(str, today_files))}")


def _write_baseline_sessions(out: Path) -> dict[str, list[Path]]:
    """The clamp of :data:`~.settings.BASELINE_CLAMP` recorded (CSV, 2 kHz, in the paired set's protocol) at
    1 g and 2 g in each session; the files by session."""
    from ..fmu import ClampPipe
    from ..generate.spec import load_spec
    from ..rig.csv_io import write_csv
    from ..rig.synthesize import synthesize_recording

    proto = load_spec(out / "pairs.toml").protocol
    rec_dir = out / "recordings"
    rec_dir.mkdir(exist_ok=True)
    sessions = {}
    with ClampPipe(2) as fmu:
        for k, (name, torque) in enumerate(BASELINE_CLAMP.items()):
            sessions[name] = []
            for level in (1.0, 2.0):
                rec = synthesize_recording({"spring": Spring.CLAMP_LAW, "torque": torque}, level, "up",
                                           sample_rate=2000.0, f_low=proto.swept[0], f_high=proto.swept[1],
                                           rate=proto.rate_hz_per_s, noise=0.002, seed=100 + 10 * k + int(level), fmu=fmu)
                path = rec_dir / f"baseline_clamp_{name.replace(' ', '_')}_{level:g}g_up.csv"
                write_csv(rec, path)
                sessions[name].append(path)
    return sessions


def baseline_predictions(out: Path, baseline_path: Path, stages: Stages) -> list[dict]:
    """One clamp recorded in the paired set's protocol at installation and twice later, against its baseline."""
    from ..predict_baseline import predict_with_baseline

    stages.start("a clamp against its own baseline: installation, unchanged, after a loss (CSV recordings)")
    sessions = _write_baseline_sessions(out)
    results = []
    for name in ("unchanged", "after a loss"):
        r = predict_with_baseline(sessions["installation"], sessions[name], baseline_path)
        r.update(session=name, true_torque_now_nm=BASELINE_CLAMP[name],
                 true_preload_loss_nm=BASELINE_CLAMP["installation"] - BASELINE_CLAMP[name],
                 command=baseline_command(baseline_path, sessions["installation"], sessions[name]))
        results.append(r)
    stages.done()
    return results


def recordings_and_predictions(out: Path, model_path: Path, stages: Stages) -> list[dict]:
    """Recordings (CSV, 5 kHz, noise 0.002, offsets) of a clamp at each of :data:`~.settings.TORQUES`, 1 g and
    2 g, and the model's answer from each clamp's two files (with its true torque, N m)."""
    from ..fmu import ClampPipe
    from ..predict import predict_files
    from ..rig.csv_io import write_csv
    from ..rig.synthesize import synthesize_recording

    stages.start("sample rig recordings (CSV, 5 kHz, noise and offsets) and their prediction")
    rec_dir = out / "recordings"
    rec_dir.mkdir(exist_ok=True)
    results = []
    with ClampPipe(2) as fmu:
        for torque in TORQUES:
            files = []
            for level in (1.0, 2.0):
                rec = synthesize_recording({"spring": Spring.CLAMP_LAW, "torque": torque}, level, "up",
                                           sample_rate=5000.0, noise=0.002, dc_offset=(0.01, -0.02),
                                           seed=int(10 * torque + level), fmu=fmu)
                path = rec_dir / f"clamp_{torque:g}Nm_{level:g}g_up.csv"
                write_csv(rec, path)
                files.append(path)
            r = predict_files(files, model_path).to_dict()
            r["true_torque_nm"] = torque
            results.append(r)
    stages.done()
    return results
