"""Tests of the baseline-referenced model and prediction (issue 17)."""
