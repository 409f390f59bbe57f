"""``clamp generate --out`` in a folder that does not exist yet; docs/features.md is what the code says."""
from pathlib import Path

import pyarrow.parquet as pq

from classifier.cli import main

ROOT = Path(__file__).resolve().parents[2]


def test_generate_creates_the_folder_of_out(capsys, tmp_path):
    spec = tmp_path / "tiny.toml"
    text = (ROOT / "datasets" / "specs" / "small.toml").read_text()
    assert "samples = 12" in text
    spec.write_text(text.replace("samples = 12", "samples = 2"))
    out = tmp_path / "new" / "deeper" / "tiny.parquet"
    code = main(["generate", "--spec", str(spec), "--out", str(out), "--workers", "1"])
    assert code == 0, capsys.readouterr().err
    assert pq.read_table(out).num_rows == 2


def test_features_md_is_generated_from_the_feature_list():
    from classifier.cli.features_doc import render
    from classifier.features import FEATURES

    text = (ROOT / "docs" / "features.md").read_text()
    assert text == render(), "docs/features.md is stale: python -m classifier.cli.features_doc > docs/features.md"
    rows = {line.split("|")[1].strip().strip("`"): line for line in text.splitlines() if line.startswith("| `")}
    for f in FEATURES:
        assert f.name in rows and f.unit in rows[f.name], f.name
