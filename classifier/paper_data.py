"""The paper's published numbers, read from ``datasets/paper/`` (the only measured data)."""
from __future__ import annotations

import pandas as pd

from .resources import data_file

PAPER_DIR = data_file("paper")


def rig_tables() -> pd.DataFrame:
    """Tables 3-5: columns torque_nm, level_g, frequency_hz, transmissibility (g = 9.8 m/s^2)."""
    return pd.read_csv(PAPER_DIR / "rig_tables_3_5.csv", comment="#")


def table2() -> pd.DataFrame:
    """Table 2 (linear identification at 5 N m): columns parameter, symbol, value, unit."""
    return pd.read_csv(PAPER_DIR / "table2.csv", comment="#")
