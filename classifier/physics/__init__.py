"""The paper's formulas and analytic frequency responses (imports nothing else of the package)."""
