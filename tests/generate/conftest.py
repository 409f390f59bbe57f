"""Shared helpers of the generator tests: the small spec and a way to write variants of it."""
from pathlib import Path

import pandas as pd
import pytest

REPO = Path(__file__).resolve().parents[2]
SMALL = REPO / "datasets" / "specs" / "small.toml"
DEFAULT = REPO / "datasets" / "specs" / "default.toml"


def variant(tmp_path: Path, name: str, replace: dict[str, str] | None = None, text: str | None = None) -> Path:
    """A copy of the small spec with exact text replacements (each must occur)."""
    text = SMALL.read_text() if text is None else text
    for old, new in (replace or {}).items():
        assert old in text, old
        text = text.replace(old, new)
    p = tmp_path / name
    p.write_text(text)
    return p


def table(path) -> pd.DataFrame:
    return pd.read_parquet(path).sort_values("sample").reset_index(drop=True)


def assert_same_rows(a: pd.DataFrame, b: pd.DataFrame):
    assert list(a.columns) == list(b.columns)
    assert len(a) == len(b)
    for col in a.columns:
        for x, y in zip(a[col], b[col]):
            if hasattr(x, "__len__") and not isinstance(x, str):
                assert list(x) == list(y) or (pd.isna(list(x)).all() and pd.isna(list(y)).all()), col
            else:
                assert x == y or (pd.isna(x) and pd.isna(y)), (col, x, y)


@pytest.fixture(scope="session")
def small_reference(tmp_path_factory):
    """The small spec generated once, in this process (1 worker, default chunks)."""
    from classifier.generate.run import generate

    out = tmp_path_factory.mktemp("ref") / "small.parquet"
    generate(SMALL, out, workers=1, progress=False)
    return out
