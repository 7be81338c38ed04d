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


_DF_HEADER = (  # text DataFlash FMT lines as ArduCopter 3.1 writes them (the tumble log's header)
    "FMT, 128, 89, FMT, BBnNZ, Type,Length,Name,Format\n"
    "FMT, 130, 45, GPS, BIHBcLLeeEefI, Status,TimeMS,Week,NSats,HDop,Lat,Lng,RelAlt,Alt,Spd,GCrs,VZ,T\n"
    "FMT, 3, 6, MODE, Mh, Mode,ThrCrs\n"
    "FMT, 13, 4, EV, B, Id\n"
)


@pytest.mark.parametrize("takeoff_events", [(28,), (16,), (28, 16)], ids=["NOT_LANDED", "TAKEOFF", "both"])
def test_dataflash_takeoff_after_a_landing_is_airborne_again(tmp_path, takeoff_events):
    """After EV LAND_COMPLETE (18) the loader kept ON_GROUND for the rest of the log: a copter that
    touched down and took off again without disarming (EV NOT_LANDED 28, old firmware also TAKEOFF 16;
    AP_Logger LogEvent) was never airborne again, so the offline trigger could never fire."""
    lines = [_DF_HEADER, "MODE, STABILIZE, 352\n", "EV, 10\n"]
    ms = 100_000_000

    def gps(rel_m: float) -> str:
        nonlocal ms
        ms += 200  # 5 Hz fixes
        return f"GPS, 3, {ms}, 1774, 9, 1.0, -39.49, 176.74, {rel_m:.2f}, {rel_m + 40:.2f}, 0.0, 0.0, 0.0, {ms}\n"

    lines += [gps(2.0 * i) for i in range(10)] + ["EV, 18\n"] + [gps(0.0) for _ in range(5)]
    lines += [f"EV, {e}\n" for e in takeoff_events] + [gps(5.0 + 10.0 * i) for i in range(30)]
    path = tmp_path / "touch_and_go.log"
    path.write_text("".join(lines))
    status = [s for _, s in load_dataflash(path) if type(s).__name__ == "StatusSample"]
    assert status[-1].armed and status[-1].landed_state == 2, (
        f"last status at 295 m above home after EV {takeoff_events}: armed={status[-1].armed} "
        f"landed_state={status[-1].landed_state}, expected armed and 2 (IN_AIR)")
