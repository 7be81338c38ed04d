"""``chute_sitl``: an autopilot-stream emulator (a test fixture and demo tool, not a real SITL).

Flies a UAV model and streams MAVLink 2 as a fixed-wing autopilot (HEARTBEAT type FIXED_WING,
autopilot ARDUPILOTMEGA, sysid 1 compid 1, ArduPlane custom modes): ATTITUDE 50 Hz,
GLOBAL_POSITION_INT 25 Hz, ALTITUDE 25 Hz, VFR_HUD 10 Hz (airspeed EAS, as ArduPlane/PX4),
EXTENDED_SYS_STATE 1 Hz, HEARTBEAT 1 Hz (ATTITUDE_QUATERNION and HIGHRES_IMU off until asked). It honours

- MAV_CMD_SET_MESSAGE_INTERVAL (511): param2 > 0 interval us, 0 default, -1 off -> ACCEPTED;
  a message it cannot produce -> UNSUPPORTED;
- MAV_CMD_DO_FLIGHTTERMINATION (185) param1 > 0.5 and MAV_CMD_DO_PARACHUTE (208) RELEASE:
  engine off, mode "TERMINATE"-like (custom mode stays, system status FLIGHT_TERMINATION),
  ACCEPTED (as PX4 / ArduPlane with AFS or CHUTE_ENABLED would).

Failures on a schedule (``--failure KIND@T[:DURATION]``): ``engine_out``, ``spin`` (loss of
control), ``free_fall`` (structural), ``telemetry_loss`` (nothing sent for DURATION s, COMMAND_ACK
included; commands received still act).

The flight is ``chute_sim.flight.FlightEmulator`` (the plant's UAV model: point mass with a TECS-like
autopilot, manoeuvres from a scenario's ``flight:`` section, one injected failure). Telemetry loss
is the emulator's own (a silent window ``T..T+DURATION``), so it combines with a flight failure.
"""

from __future__ import annotations

import argparse
import json
import math
import select
import sys
import time
from dataclasses import dataclass, field
from typing import Any

from chute_sim.flight import Failure as FlightFailure
from chute_sim.flight import (RHO0_KGPM3, FlightConfig, FlightEmulator, FlightSample, air_density_kgpm3,
                              load_flight_config)

from chute_recovery.mavlink import mavlink, mavutil
from chute_recovery.mavlink.convert import EARTH_RADIUS_M, G0_MPS2

HOME_LAT_DEG, HOME_LON_DEG = 47.3977, 8.5456  # PX4 SITL's default home (Zurich)
ARDUPLANE_FBWA, ARDUPLANE_AUTO = 5, 10  # ArduPlane custom modes (mode_mapping_apm)
DEFAULT_RATES_HZ = {
    "ATTITUDE": 50.0, "GLOBAL_POSITION_INT": 25.0, "ALTITUDE": 25.0, "VFR_HUD": 10.0,
    "EXTENDED_SYS_STATE": 1.0, "HEARTBEAT": 1.0, "ATTITUDE_QUATERNION": 0.0, "HIGHRES_IMU": 0.0,
}
FAILURES = ("engine_out", "spin", "free_fall", "telemetry_loss")


def make_flight(config: dict | None = None, failure: "Failure | None" = None) -> FlightEmulator:
    """``chute_sim.flight.FlightEmulator`` from a ``flight:`` dict plus one scheduled flight failure."""
    cfg = FlightConfig.from_dict(config or {})
    if failure is not None and failure.flight_kind is not None:
        if cfg.failure is not None:
            raise ValueError("one flight failure only (chute_sim.flight models one): the scenario already has "
                             f"{cfg.failure.kind}@{cfg.failure.t_s}")
        cfg.failure = FlightFailure(kind=failure.flight_kind, t_s=failure.at_s)
    return FlightEmulator(cfg)


def terminate_flight(flight: FlightEmulator) -> None:
    """Engine off as an autopilot's flight termination would: an engine-out failure from now on
    (a failure already in progress — spin, free fall — keeps going; it has no engine either)."""
    if flight.cfg.failure is None or flight.cfg.failure.t_s > flight.t_s:
        flight.cfg.failure = FlightFailure(kind="engine_out", t_s=flight.t_s, glide_s=0.0)


@dataclass
class Failure:
    """One scheduled failure."""

    kind: str
    at_s: float
    duration_s: float = math.inf

    @property
    def flight_kind(self) -> str | None:
        """The ``chute_sim.flight`` failure kind (None: telemetry loss is the emulator's own)."""
        return {"engine_out": "engine_out", "spin": "loss_of_control", "free_fall": "free_fall"}.get(self.kind)

    @classmethod
    def parse(cls, text: str) -> "Failure":
        """``KIND@T[:DURATION]``, e.g. ``spin@20`` or ``telemetry_loss@5:3``."""
        try:
            kind, rest = text.split("@", 1)
            at, _, dur = rest.partition(":")
            failure = cls(kind.strip(), float(at), float(dur) if dur else math.inf)
        except ValueError:
            raise ValueError(f"failure {text!r}: expected KIND@T[:DURATION]") from None
        if failure.kind not in FAILURES:
            raise ValueError(f"failure kind {failure.kind!r}: choose from {FAILURES}")
        if not math.isfinite(failure.at_s) or not failure.duration_s > 0:  # NaN: never fails, never silent
            raise ValueError(f"failure {text!r}: T must be finite and DURATION > 0 s")
        return failure


@dataclass
class AutopilotEmulator:
    """Streams and command handling of a fixed-wing autopilot over one flight model (ROS-free)."""

    flight: Any
    failures: list[Failure] = field(default_factory=list)
    system_id: int = 1
    component_id: int = 1
    rates_hz: dict[str, float] = field(default_factory=lambda: dict(DEFAULT_RATES_HZ))

    def __post_init__(self) -> None:
        self.encoder = mavlink.MAVLink(None, srcSystem=self.system_id, srcComponent=self.component_id)
        self.intervals_s = {name: (1.0 / hz if hz > 0 else math.inf) for name, hz in self.rates_hz.items()}
        self._next_s = {name: 0.0 for name in self.intervals_s}
        self.terminated = False
        self.sent: dict[str, int] = {}
        self.commands: list[tuple[int, float]] = []  # (command, param1) received
        self.t_s = 0.0
        self.dt_s = self.flight.cfg.dt_s
        self.last: FlightSample = self.flight.sample()

    def _silenced(self) -> bool:
        return not self.last.telemetry_ok or any(
            f.kind == "telemetry_loss" and f.at_s <= self.t_s < f.at_s + f.duration_s for f in self.failures)

    def step(self) -> list[bytes]:
        """Advance the flight one step (``dt_s``) and return the frames due now."""
        state = self.last = self.flight.step()
        self.t_s = state.t_s
        if self._silenced():
            return []
        frames = []
        for name, interval in self.intervals_s.items():
            if interval == math.inf or self.t_s + 1e-9 < self._next_s[name]:
                continue
            self._next_s[name] = max(self._next_s[name] + interval, self.t_s)
            frames.append(self._pack(self._message(name, state)))
            self.sent[name] = self.sent.get(name, 0) + 1
        return frames

    def _pack(self, msg: Any) -> bytes:
        buf = msg.pack(self.encoder)
        self.encoder.seq = (self.encoder.seq + 1) % 256
        return bytes(buf)

    def _message(self, name: str, s: FlightSample) -> Any:
        e = self.encoder
        boot_ms = s.time_boot_ms & 0xFFFFFFFF
        lat = HOME_LAT_DEG + math.degrees(s.north_m / EARTH_RADIUS_M)
        lon = HOME_LON_DEG + math.degrees(s.east_m / (EARTH_RADIUS_M * math.cos(math.radians(HOME_LAT_DEG))))
        heading_deg = math.degrees(s.yaw_rad) % 360.0
        if name == "ATTITUDE":
            return e.attitude_encode(boot_ms, s.roll_rad, s.pitch_rad, s.yaw_rad, s.rollspeed_radps,
                                     s.pitchspeed_radps, s.yawspeed_radps)
        if name == "ATTITUDE_QUATERNION":
            cr, sr = math.cos(s.roll_rad / 2), math.sin(s.roll_rad / 2)
            cp, sp = math.cos(s.pitch_rad / 2), math.sin(s.pitch_rad / 2)
            cy, sy = math.cos(s.yaw_rad / 2), math.sin(s.yaw_rad / 2)
            q = (cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
                 cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy)  # ZYX Euler -> quaternion
            return e.attitude_quaternion_encode(boot_ms, *q, s.rollspeed_radps, s.pitchspeed_radps, s.yawspeed_radps)
        if name == "GLOBAL_POSITION_INT":
            return e.global_position_int_encode(
                boot_ms, int(lat * 1e7), int(lon * 1e7), int(round(s.altitude_amsl_m * 1000)),
                int(round(s.altitude_relative_m * 1000)), int(round(s.v_north_mps * 100)),
                int(round(s.v_east_mps * 100)), int(round(-s.vertical_speed_mps * 100)),  # vz cm/s DOWN
                int(heading_deg * 100) % 36000)
        if name == "ALTITUDE":
            return e.altitude_encode(boot_ms * 1000, s.altitude_monotonic_m, s.altitude_amsl_m, s.altitude_local_m,
                                     s.altitude_relative_m, s.altitude_terrain_m, s.bottom_clearance_m)
        if name == "VFR_HUD":
            cfg = self.flight.cfg
            throttle = int(min(100, max(0, 100 * s.thrust_n / cfg.thrust_max_n)))
            # airspeed: "typically CAS or IAS" (common.xml); ArduPlane and PX4 send EAS = TAS sqrt(rho / rho0)
            rho = air_density_kgpm3(s.altitude_amsl_m, cfg.temperature_offset_k)
            eas = s.airspeed_mps * math.sqrt(rho / RHO0_KGPM3)
            return e.vfr_hud_encode(eas, s.vx_mps, int(heading_deg) % 360, throttle, s.altitude_amsl_m,
                                    s.vertical_speed_mps)
        if name == "HEARTBEAT":
            base = mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | (mavlink.MAV_MODE_FLAG_SAFETY_ARMED if s.armed else 0)
            status = (mavlink.MAV_STATE_FLIGHT_TERMINATION if self.terminated
                      else mavlink.MAV_STATE_CRITICAL if s.phase.startswith("failure") else mavlink.MAV_STATE_ACTIVE)
            return e.heartbeat_encode(mavlink.MAV_TYPE_FIXED_WING, mavlink.MAV_AUTOPILOT_ARDUPILOTMEGA,
                                      base, ARDUPLANE_AUTO, status)
        if name == "EXTENDED_SYS_STATE":
            return e.extended_sys_state_encode(mavlink.MAV_VTOL_STATE_UNDEFINED, s.landed_state)
        if name == "HIGHRES_IMU":
            az = -s.load_factor_g * G0_MPS2  # FRD body, specific force along -z (lift-dominated)
            return e.highres_imu_encode(boot_ms * 1000, 0.0, 0.0, az, s.rollspeed_radps, s.pitchspeed_radps,
                                        s.yawspeed_radps, 0, 0, 0, 1013.25, 0, s.altitude_amsl_m, 20.0, 0x1FFF)
        raise KeyError(name)

    def handle(self, msg: Any) -> list[bytes]:
        """React to one received message; returns reply frames (COMMAND_ACK; none during a telemetry loss)."""
        if msg.get_type() != "COMMAND_LONG" or msg.target_system not in (0, self.system_id) or \
                msg.target_component not in (0, self.component_id):
            return []
        self.commands.append((int(msg.command), float(msg.param1)))
        result = mavlink.MAV_RESULT_UNSUPPORTED
        if msg.command == mavlink.MAV_CMD_SET_MESSAGE_INTERVAL:
            result = self._set_interval(int(msg.param1), float(msg.param2))
        elif msg.command == mavlink.MAV_CMD_DO_FLIGHTTERMINATION:
            result = mavlink.MAV_RESULT_ACCEPTED if msg.param1 > 0.5 else mavlink.MAV_RESULT_FAILED
            if msg.param1 > 0.5:
                self._terminate()
        elif msg.command == mavlink.MAV_CMD_DO_PARACHUTE:
            result = mavlink.MAV_RESULT_ACCEPTED if round(msg.param1) in (0, 1, 2) else mavlink.MAV_RESULT_DENIED
            if round(msg.param1) == mavlink.PARACHUTE_RELEASE:
                self._terminate()
        if self._silenced():  # the downlink is lost: the command acts, its COMMAND_ACK is not sent either
            return []
        ack = self.encoder.command_ack_encode(msg.command, result, 0, 0, msg.get_srcSystem(), msg.get_srcComponent())
        return [self._pack(ack)]

    def _terminate(self) -> None:
        self.terminated = True
        terminate_flight(self.flight)

    def _set_interval(self, msg_id: int, interval_us: float) -> int:
        name = mavlink.mavlink_map[msg_id].msgname if msg_id in mavlink.mavlink_map else None
        if name not in self.intervals_s:
            return mavlink.MAV_RESULT_UNSUPPORTED
        if interval_us < 0:
            self.intervals_s[name] = math.inf
        elif interval_us == 0:
            hz = DEFAULT_RATES_HZ[name]
            self.intervals_s[name] = 1.0 / hz if hz > 0 else math.inf
        else:
            self.intervals_s[name] = interval_us * 1e-6
            self._next_s[name] = min(self._next_s[name], self.t_s)
        return mavlink.MAV_RESULT_ACCEPTED


def run(emulator: AutopilotEmulator, connection: str, duration_s: float, speed: float = 1.0) -> dict:
    """Real-time loop: step the emulator, write frames, answer commands; returns counters."""
    conn = mavutil.mavlink_connection(connection, source_system=emulator.system_id,
                                      source_component=emulator.component_id)
    parser = mavlink.MAVLink(None)
    parser.robust_parsing = True
    start = time.monotonic()
    sim_t = 0.0
    fd = conn.port.fileno()
    try:
        while duration_s <= 0 or sim_t < duration_s:
            for frame in emulator.step():
                conn.write(frame)
            sim_t = emulator.t_s
            delay = start + sim_t / speed - time.monotonic()
            ready, _, _ = select.select([fd], [], [], max(0.0, delay))
            while ready:
                data = conn.recv(4096)
                if not data:
                    break
                for msg in parser.parse_buffer(bytes(data)) or []:
                    if msg.get_type() != "BAD_DATA":
                        for frame in emulator.handle(msg):
                            conn.write(frame)
                ready, _, _ = select.select([fd], [], [], 0)
            if delay > 0:
                rest = start + sim_t / speed - time.monotonic()
                if rest > 0:
                    time.sleep(rest)
    except KeyboardInterrupt:
        pass
    finally:
        conn.close()
    return {"sim_time_s": sim_t, "sent": emulator.sent, "commands": emulator.commands,
            "terminated": emulator.terminated, "phase": emulator.last.phase,
            "height_agl_m": emulator.last.height_agl_m}


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``chute_sitl``."""
    parser = argparse.ArgumentParser(prog="chute_sitl", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--connection", default="udpout:127.0.0.1:14550",
                        help="where to stream (ArduPilot SITL streams to udp 14550 the same way)")
    parser.add_argument("--scenario", default="", help="scenario YAML whose flight: section sets UAV and manoeuvres")
    parser.add_argument("--height", type=float, default=None, help="initial height above home, m")
    parser.add_argument("--speed-mps", type=float, default=None, help="commanded equivalent airspeed")
    parser.add_argument("--failure", action="append", default=[],
                        help="KIND@T[:DURATION], KIND in " + ",".join(FAILURES) + " (one flight failure)")
    parser.add_argument("--duration", type=float, default=0.0, help="seconds (0 = until Ctrl-C)")
    parser.add_argument("--rate", type=float, default=1.0, help="x real time")
    parser.add_argument("--sysid", type=int, default=1)
    args = parser.parse_args(argv)
    try:
        failures = [Failure.parse(f) for f in args.failure]
        flight_failures = [f for f in failures if f.flight_kind is not None]
        if len(flight_failures) > 1:
            raise ValueError("one flight failure only (engine_out, spin or free_fall)")
        config = load_flight_config(args.scenario).to_dict() if args.scenario else {}
        if args.height is not None:
            config["height_m"] = args.height
        if args.speed_mps is not None:
            config["speed_mps"] = args.speed_mps
        flight = make_flight(config, flight_failures[0] if flight_failures else None)
    except (ValueError, OSError) as exc:
        parser.error(str(exc))
    emulator = AutopilotEmulator(flight, failures, system_id=args.sysid)
    print(json.dumps({"streaming_to": args.connection, "sysid": args.sysid,
                      "failures": [f.__dict__ for f in failures]}), flush=True)
    result = run(emulator, args.connection, args.duration, args.rate)
    print(json.dumps(result, default=str), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
