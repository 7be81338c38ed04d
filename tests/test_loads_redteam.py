"""Red-team findings on the loads monitor: each test states the defect it guards (observed vs expected)."""

from __future__ import annotations

import pytest
from trigger_helpers import SRC  # noqa: F401  (puts the chute_recovery sources on sys.path)

from chute_recovery.loads_logic import LoadsLogic, TrainSnapshot

MEMBERS = ("extraction_line", "canopy", "suspension_lines", "sling")


def by_member(out):
    return {m.member: m for m in out.members}


def test_total_line_rating_uses_the_plants_line_count():
    """A plant with 24 lines (TrainState.n_suspension_lines) and the loads parameter at 40: the total rating
    was 40 × 2000 N = 80 kN, so MS(total) = +1.07 while MS(each) = +0.244 for the same peak (chute_sim's
    summary: +0.244 for both). The total's rating must be per-line rating × the count the tension is split by."""
    total = 38_577.3  # uav_open_300m_p20 with 24 lines: the sim's suspension_lines_total peak
    out, _ = LoadsLogic().on_train(TrainSnapshot(0.0, (100.0, 200.0, total, 300.0), MEMBERS, n_suspension_lines=24))
    m = by_member(out)
    expected = 24 * 2000.0 / total - 1.0
    assert m["suspension_lines_total"].rated_strength_n == pytest.approx(48_000.0), (
        f"rated total {m['suspension_lines_total'].rated_strength_n} N, expected 24 × 2000 N")
    assert m["suspension_lines_total"].margin_of_safety == pytest.approx(expected, rel=1e-9), (
        f"MS total {m['suspension_lines_total'].margin_of_safety:.4f}, expected {expected:.4f} (= MS each "
        f"{m['suspension_line_each'].margin_of_safety:.4f})")
    assert m["suspension_line_each"].margin_of_safety == pytest.approx(expected, rel=1e-9)
