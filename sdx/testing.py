"""Helpers for plugin authors' own test suites.

# tests/test_my_hand.py
from sdx.testing import assert_hand_conforms
def test_conforms():
    assert_hand_conforms("my_hand")        # or a path to hand.yaml
"""

from __future__ import annotations

from sdx.hands.check import HandReport, check_hand

__all__ = ["assert_hand_conforms", "check_hand"]


def assert_hand_conforms(name_or_path: str) -> HandReport:
    """Run `check_hand` and raise AssertionError listing every failed check."""
    report = check_hand(name_or_path)
    if not report.passed:
        lines = "\n".join(f"  {r.name}: {r.detail}" for r in report.failures)
        raise AssertionError(f"hand {report.hand} fails the sdx conformance check:\n{lines}")
    return report
