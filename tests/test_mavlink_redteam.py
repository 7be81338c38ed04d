"""Red-team findings on the MAVLink side (bridge conversion, DataFlash loader): each test pins a
defect found by adversarial inputs or the real logs of ../shared/logs, so it cannot come back."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "ros2_ws" / "src" / "chute_recovery"))

from chute_recovery.mavlink.convert import AttitudeSample  # noqa: E402
from chute_recovery.mavlink.dataflash import load_dataflash  # noqa: E402
from test_mavlink_tlog import TUMBLE, needs_logs  # noqa: E402

DEG = math.pi / 180


def _wrap(a: float) -> float:
    return math.atan2(math.sin(a), math.cos(a))


@needs_logs
def test_dataflash_text_log_rates_are_not_zeroed_by_shared_stamps():
    """The text log stamps its 10 Hz ATT in pairs (one stamp per 0.2 s GPS fix). The loader derived
    the body rates before spreading the stamps, so every second ATT of a pair had dt = 0 and got
    rates (0, 0, 0): during the tumble the rate magnitude read 218, 0, 169, 0, ... deg/s and the
    tumble trigger (every sample over 0.3 s above 200 deg/s) could never persist. Each derived rate
    must be the difference quotient over the sample's own (spread) stamps."""
    samples = load_dataflash(TUMBLE)
    att = [(t, s) for t, s in samples if isinstance(s, AttitudeSample)]
    t0 = samples[0][0]
    checked = 0
    for (ta, a), (tb, b) in zip(att, att[1:]):
        if not 91.0 < tb - t0 < 105.0:
            continue
        dt = tb - ta
        expected = (_wrap(b.roll_rad - a.roll_rad) / dt, (b.pitch_rad - a.pitch_rad) / dt,
                    _wrap(b.yaw_rad - a.yaw_rad) / dt)
        ours = (b.rollspeed_radps, b.pitchspeed_radps, b.yawspeed_radps)
        for name, e, o in zip(("roll", "pitch", "yaw"), expected, ours):
            assert o == pytest.approx(e, abs=1e-6), (
                f"t={tb - t0:.2f} s {name} rate: ours {o / DEG:.1f} deg/s, difference quotient over the spread "
                f"stamps {e / DEG:.1f} deg/s (tolerance 1e-6 rad/s)")
        checked += 1
    assert checked > 100, f"only {checked} ATT pairs in the tumble window"
