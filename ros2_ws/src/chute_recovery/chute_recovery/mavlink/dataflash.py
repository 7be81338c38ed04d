"""ArduPilot DataFlash logs (.bin binary, .log text) -> the bridge's samples, via pymavlink DFReader.

- ATT: Roll/Pitch/Yaw in degrees -> rad (yaw wrapped to (-pi, pi]). DataFlash ATT carries no
  body rates; they come from IMU GyrX/GyrY/GyrZ (rad/s) when the log has IMU, else from the
  difference quotients of successive ATT angles (wrapped) through the ZYX Euler kinematics
  (``_body_rates``) at the midpoint attitude — not the Euler-angle rates themselves, which blow up
  near +-90 deg pitch (a slow yaw at 85 deg pitch would read as a tumble).
- GPS: RelAlt m above home, Alt m AMSL, VZ m/s positive DOWN -> vertical_speed = -VZ. Logs whose
  GPS has no RelAlt (ArduPilot after the 3.x series) are refused with a ValueError naming it.
- CTUN: BarAlt m above home (baro), CRate/CRt cm/s positive UP — used between GPS fixes (GPS is
  5 Hz, CTUN 10 Hz) with the latest GPS vertical speed, or CRate when no GPS is fresh.
- MODE, EV (10 ARMED, 11 DISARMED, 16 TAKEOFF, 18 LAND_COMPLETE, 28 NOT_LANDED; ArduPilot AP_Logger
  LogEvent) -> a StatusSample at 1 Hz and on each change. DataFlash has no landed state: IN_AIR is
  inferred from armed and height above home > 2 m, ON_GROUND after LAND_COMPLETE or disarm until
  the next ARMED, TAKEOFF or NOT_LANDED.

Returns time-ordered (t_s, sample) with t_s the log's own timestamps (seconds). Text logs of
old firmware stamp messages only at GPS fixes (0.2 s steps), so several samples of one kind share
a stamp; ``spread_stamps`` spaces each such group evenly up to the next distinct stamp of that
kind (t_i = t_g + i (t_next - t_g) / n), keeping every kind's stamps strictly increasing.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

from chute_recovery.mavlink import mavlink, mavutil
from chute_recovery.mavlink.convert import AltitudeSample, AttitudeSample, Sample, StatusSample

NAN = float("nan")
DEG = math.pi / 180.0
# AP_Logger LogEvent ids (TAKEOFF 16 in old firmware only; NOT_LANDED 28 is logged when leaving the ground)
EV_ARMED, EV_DISARMED, EV_TAKEOFF, EV_LAND_COMPLETE, EV_NOT_LANDED = 10, 11, 16, 18, 28
AIRBORNE_HEIGHT_M = 2.0  # above home: clear of ground effect / GPS-baro offset at power-up
GPS_FRESH_S = 0.5  # GPS logs at 5 Hz: two missed fixes


def _wrap(angle_rad: float) -> float:
    return math.atan2(math.sin(angle_rad), math.cos(angle_rad))


def _mode(msg, vehicle_type: int) -> str:
    mode = getattr(msg, "Mode", "")
    if isinstance(mode, str):
        return mode
    mapping = mavutil.mode_mapping_bynumber(vehicle_type) or {}
    return mapping.get(int(mode), f"Mode({int(mode)})")


def _altitude(boot_ms: int, amsl_m: float, relative_m: float, up_mps: float, source: str) -> AltitudeSample:
    """An altitude sample with what a DataFlash log has (AMSL, above home, climb rate); the rest unknown."""
    return AltitudeSample(time_boot_ms=boot_ms, altitude_monotonic_m=NAN, altitude_amsl_m=amsl_m, altitude_local_m=NAN,
                          altitude_relative_m=relative_m, altitude_terrain_m=NAN, bottom_clearance_m=NAN,
                          vertical_speed_mps=up_mps, source=source)


def load_dataflash(path: str | Path) -> list[tuple[float, Sample]]:
    """(t_s, sample) of a DataFlash log (module docstring conversion), time-ordered."""
    log = mavutil.mavlink_connection(str(path))
    out: list[tuple[float, Sample]] = []
    vehicle_type = mavlink.MAV_TYPE_QUADROTOR
    t0 = None
    derive_rates: set[int] = set()  # ids of ATT samples whose rates are difference quotients
    gyro: tuple[float, float, float, float] | None = None  # (t, p, q, r)
    gps: tuple[float, float, float, float] | None = None  # (t, rel, amsl, v_up)
    armed = False
    landed = False
    height_m = NAN
    mode = ""
    last_status_t = -math.inf
    while True:
        m = log.recv_msg()
        if m is None:
            break
        mtype = m.get_type()
        t = float(getattr(m, "_timestamp", 0.0))
        t0 = t if t0 is None else t0
        boot_ms = int(getattr(m, "TimeMS", (t - t0) * 1000.0)) & 0xFFFFFFFF
        if mtype == "MSG" and "plane" in str(getattr(m, "Message", "")).lower():
            vehicle_type = mavlink.MAV_TYPE_FIXED_WING
        elif mtype == "IMU":
            gyro = (t, float(m.GyrX), float(m.GyrY), float(m.GyrZ))
        elif mtype == "ATT":
            roll, pitch, yaw = float(m.Roll) * DEG, float(m.Pitch) * DEG, _wrap(float(m.Yaw) * DEG)
            fresh_gyro = gyro is not None and t - gyro[0] < 0.1
            p, q, r = gyro[1:] if fresh_gyro else (0.0, 0.0, 0.0)
            sample = AttitudeSample(time_boot_ms=boot_ms, roll_rad=roll, pitch_rad=pitch, yaw_rad=yaw,
                                    rollspeed_radps=p, pitchspeed_radps=q, yawspeed_radps=r, source="DF:ATT")
            if not fresh_gyro:
                derive_rates.add(id(sample))  # after the stamps are spread (a shared stamp has dt = 0)
            out.append((t, sample))
        elif mtype == "GPS" and int(getattr(m, "Status", 0)) >= 3:
            if not hasattr(m, "RelAlt"):
                raise ValueError(f"{path}: GPS message without a RelAlt field (fields {m.get_fieldnames()}): "
                                 "ArduPilot logs after the 3.x series are not supported by this loader")
            gps = (t, float(m.RelAlt), float(m.Alt), -float(m.VZ))
            height_m = gps[1]
            out.append((t, _altitude(boot_ms, amsl_m=gps[2], relative_m=gps[1], up_mps=gps[3], source="DF:GPS")))
        elif mtype == "CTUN":
            bar = float(getattr(m, "BarAlt", NAN))
            crate = getattr(m, "CRate", getattr(m, "CRt", None))
            fresh = gps is not None and t - gps[0] < GPS_FRESH_S
            v_up = gps[3] if fresh else (float(crate) / 100.0 if crate is not None else NAN)
            if math.isfinite(bar):
                height_m = bar
                out.append((t, _altitude(boot_ms, amsl_m=gps[2] if fresh else NAN, relative_m=bar, up_mps=v_up,
                                         source="DF:CTUN")))
        elif mtype == "MODE":
            mode = _mode(m, vehicle_type)
            last_status_t = -math.inf
        elif mtype == "EV":
            ev = int(m.Id)
            if ev == EV_ARMED:
                armed, landed = True, False
            elif ev == EV_DISARMED:
                armed = False
            elif ev == EV_LAND_COMPLETE:
                landed = True
            elif ev in (EV_TAKEOFF, EV_NOT_LANDED):
                landed = False
            last_status_t = -math.inf
        if t - last_status_t >= 1.0 and mode:
            last_status_t = t
            in_air = armed and not landed and math.isfinite(height_m) and height_m > AIRBORNE_HEIGHT_M
            base_mode = mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | (mavlink.MAV_MODE_FLAG_SAFETY_ARMED if armed else 0)
            out.append((t, StatusSample(
                1, 1, vehicle_type, mavlink.MAV_AUTOPILOT_ARDUPILOTMEGA, base_mode, 0, mode,
                mavlink.MAV_STATE_ACTIVE if armed else mavlink.MAV_STATE_STANDBY, armed,
                mavlink.MAV_LANDED_STATE_IN_AIR if in_air else mavlink.MAV_LANDED_STATE_ON_GROUND)))
    return _difference_rates(spread_stamps(out), derive_rates)


def _body_rates(roll: float, pitch: float, roll_dot: float, pitch_dot: float, yaw_dot: float) -> tuple[float, float, float]:
    """Body rates (p, q, r) from ZYX Euler-angle rates (strapdown kinematics, e.g. Stevens & Lewis eq. 1.4-4):
    p = phi' - psi' sin(theta), q = theta' cos(phi) + psi' sin(phi) cos(theta),
    r = -theta' sin(phi) + psi' cos(phi) cos(theta)."""
    sr, cr, sp, cp = math.sin(roll), math.cos(roll), math.sin(pitch), math.cos(pitch)
    return roll_dot - yaw_dot * sp, pitch_dot * cr + yaw_dot * sr * cp, -pitch_dot * sr + yaw_dot * cr * cp


def _difference_rates(samples: list[tuple[float, Sample]], ids: set[int]) -> list[tuple[float, Sample]]:
    """Rates of the ATT samples in ``ids`` from difference quotients of successive ATT angles over their
    (spread) stamps (wrapped), turned into body rates at the midpoint attitude (module docstring); 0 for the first."""
    out: list[tuple[float, Sample]] = []
    prev: tuple[float, AttitudeSample] | None = None
    for t, s in samples:
        if isinstance(s, AttitudeSample):
            if id(s) in ids:
                if prev is not None and t > prev[0]:
                    dt, a = t - prev[0], prev[1]
                    d_roll, d_pitch, d_yaw = _wrap(s.roll_rad - a.roll_rad), s.pitch_rad - a.pitch_rad, \
                        _wrap(s.yaw_rad - a.yaw_rad)
                    p, q, r = _body_rates(a.roll_rad + 0.5 * d_roll, a.pitch_rad + 0.5 * d_pitch,
                                          d_roll / dt, d_pitch / dt, d_yaw / dt)
                    s = replace(s, rollspeed_radps=p, pitchspeed_radps=q, yawspeed_radps=r)
            prev = (t, s)
        out.append((t, s))
    return out


def spread_stamps(samples: list[tuple[float, Sample]], last_period_s: float = 0.1) -> list[tuple[float, Sample]]:
    """Make each sample kind's stamps strictly increasing (module docstring); time-ordered result."""
    by_kind: dict[type, list[int]] = {}
    for i, (_, sample) in enumerate(samples):
        by_kind.setdefault(type(sample), []).append(i)
    times = [t for t, _ in samples]
    for idx in by_kind.values():
        j = 0
        while j < len(idx):
            k = j
            while k + 1 < len(idx) and times[idx[k + 1]] <= times[idx[j]]:
                k += 1
            n = k - j + 1
            if n > 1:
                t_g = times[idx[j]]
                t_next = times[idx[k + 1]] if k + 1 < len(idx) else t_g + n * last_period_s
                for m in range(n):
                    times[idx[j + m]] = t_g + m * (t_next - t_g) / n
            j = k + 1
    out = [(times[i], samples[i][1]) for i in range(len(samples))]
    out.sort(key=lambda ts: ts[0])
    return out
