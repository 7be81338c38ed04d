"""Red-team findings on the UAV flight emulation and the autopilot side (chute_sim.flight,
chute_sitl's stream, the external plant's fire state), each pinned by the test that showed it."""

from __future__ import annotations

import math
import re

import pytest

from chute_recovery.mavlink import mavlink
from chute_recovery.mavlink.sitl import AutopilotEmulator, Failure, make_flight
from chute_recovery.plant_core import ExternalUavTracker
from chute_sim.flight import RHO0_KGPM3, FlightConfig, FlightEmulator, air_density_kgpm3

NAN = float("nan")


# -- bad flight sections: an error naming the field, not a silent other flight or a crash mid-run ----------

@pytest.mark.parametrize("flight,field", [
    ({"failure": {"kind": "loss_of_control", "t_s": NAN}}, "flight.failure.t_s"),  # never failed: a missed case
    ({"failure": {"kind": "loss_of_control", "t_s": 1.0, "loc_roll_tau_s": 0.0}}, "loc_roll_tau_s"),  # ZeroDivision
    ({"failure": {"kind": "loss_of_control", "t_s": 1.0, "loc_pitch_tau_s": -0.5}}, "loc_pitch_tau_s"),
    ({"failure": {"kind": "free_fall", "t_s": 1.0, "ff_pitch_tau_s": 0.0}}, "ff_pitch_tau_s"),
    ({"failure": {"kind": "engine_out", "t_s": 1.0, "glide_s": -1.0}}, "glide_s"),
    ({"manoeuvres": [{"kind": "altitude", "t_s": 0.0}]}, "manoeuvres[0].height_m"),  # climbed for ever at 5 m/s
    ({"manoeuvres": [{"kind": "altitude", "t_s": 0.0, "height_m": 350.0, "rate_mps": 0.0}]}, "rate_mps"),
    ({"manoeuvres": [{"kind": "speed", "t_s": 0.0}]}, "manoeuvres[0].speed_mps"),  # full thrust for ever
    ({"manoeuvres": [{"kind": "turn", "t_s": 0.0, "duration_s": 5.0, "bank_deg": NAN}]}, "bank_deg"),  # flew 70 deg
    ({"manoeuvres": [{"kind": "turn", "t_s": NAN, "duration_s": 5.0, "bank_deg": 30.0},
                     {"kind": "turn", "t_s": 1.0, "duration_s": 5.0, "bank_deg": 30.0}]}, "manoeuvres[0].t_s"),
])
def test_a_bad_failure_or_manoeuvre_field_is_an_error_naming_it(flight, field):
    """Before: all accepted; a NaN failure time never failed, a NaN bank flew a 70° turn, an altitude or
    speed manoeuvre without its target climbed / accelerated for ever, a NaN start time blocked every
    later manoeuvre, a zero time constant raised ZeroDivisionError in the middle of the flight."""
    with pytest.raises(ValueError, match=re.escape(field)):
        FlightEmulator(FlightConfig.from_dict(flight)).run(3.0)


# -- chute_sitl's VFR_HUD.airspeed is what an autopilot sends: EAS/CAS, not true airspeed ------------------

def decoded(frames: list[bytes], name: str) -> list:
    parser = mavlink.MAVLink(None)
    return [m for f in frames for m in (parser.parse_buffer(f) or []) if m.get_type() == name]


def test_sitl_vfr_hud_airspeed_is_equivalent_airspeed_like_an_autopilot():
    """MAVLink common VFR_HUD.airspeed: 'typically calibrated airspeed (CAS) or indicated airspeed (IAS)';
    ArduPlane sends its airspeed sensor's EAS, PX4 EAS (PX4 PR 14858). The emulator flies 35 m/s EAS at
    4000 m AMSL (TAS 42.8 m/s) and sent the TAS."""
    emu = AutopilotEmulator(make_flight({"height_m": 3900.0, "home_amsl_m": 100.0, "speed_mps": 35.0}))
    frames = [f for _ in range(200) for f in emu.step()]
    hud = decoded(frames, "VFR_HUD")[-1]
    tas = emu.last.airspeed_mps
    assert tas > 41.0, f"emulated TAS {tas:.2f} m/s at 4000 m"
    assert hud.airspeed == pytest.approx(35.0, abs=0.3), (
        f"VFR_HUD.airspeed {hud.airspeed:.2f} m/s vs commanded EAS 35 m/s (TAS {tas:.2f} m/s), tolerance 0.3 m/s")


# -- the external plant's airspeed fallback: the air-relative horizontal speed in true airspeed -------------

@pytest.mark.parametrize("height_m", [300.0, 3900.0])
def test_external_fire_from_airspeed_alone_has_the_true_air_relative_speed(height_m):
    """Beside an autopilot whose GLOBAL_POSITION_INT is not fresh, /uav/velocity has north/east NaN and the
    VFR_HUD speeds; the fire took VFR_HUD.airspeed (the whole air-relative speed, EAS) as the horizontal
    speed and added the vertical speed again: 2 s into a spin at 300 m the rocket started at 27.6 m/s
    instead of the UAV's 23.5 m/s (loads ~ V², +37 %); at 4000 m AMSL 32.4 m/s instead of 28.7 m/s."""
    cfg = {"height_m": height_m, "home_amsl_m": 100.0, "speed_mps": 35.0,
           "failure": {"kind": "loss_of_control", "t_s": 1.0}}
    emu = AutopilotEmulator(make_flight(cfg))
    frames = [f for _ in range(300) for f in emu.step()]  # 3 s: 2 s into the spin; VFR_HUD at 10 Hz
    hud = decoded(frames, "VFR_HUD")[-1]  # sent at 3.00 s, the last step
    s = emu.last
    tr = ExternalUavTracker()
    t = s.t_s
    assert tr.on_altitude(t, t, s.altitude_amsl_m, s.altitude_relative_m, s.altitude_terrain_m,
                          s.vertical_speed_mps) is None
    assert tr.on_velocity(t, t, NAN, NAN, hud.climb, hud.groundspeed, hud.airspeed) is None
    st, problem = tr.fire_state(t)
    assert problem == "" and st.speed_source == "airspeed", (problem, st)
    speed = math.hypot(st.horizontal_speed_mps, st.vertical_speed_mps)
    assert speed == pytest.approx(s.airspeed_mps, rel=0.02), (
        f"speed at fire {speed:.2f} m/s vs the emulated UAV's true airspeed {s.airspeed_mps:.2f} m/s (2 %)")
    assert st.horizontal_speed_mps == pytest.approx(s.vx_mps, rel=0.03, abs=0.3), (
        f"horizontal {st.horizontal_speed_mps:.2f} m/s vs {s.vx_mps:.2f} m/s (3 %)")


def test_external_airspeed_uses_the_scenarios_hot_or_cold_day():
    """TAS = EAS sqrt(rho0 / rho(h, ISA + dT)): a +30 K day is thinner air, so more TAS for one EAS."""
    eas, amsl = 40.0, 2000.0
    speeds = {}
    for dt_k in (0.0, 30.0):
        tr = ExternalUavTracker(temperature_offset_k=dt_k)
        tr.on_altitude(1.0, 1.0, amsl, 1900.0, NAN, 0.0)
        tr.on_velocity(1.0, 1.0, NAN, NAN, 0.0, NAN, eas)
        speeds[dt_k] = tr.fire_state(1.0)[0].horizontal_speed_mps
        want = eas * math.sqrt(RHO0_KGPM3 / air_density_kgpm3(amsl, dt_k))
        assert speeds[dt_k] == pytest.approx(want, rel=1e-9), f"dT {dt_k} K: {speeds[dt_k]:.3f} vs {want:.3f} m/s"
    assert speeds[30.0] > speeds[0.0]


# -- chute_sitl's telemetry loss: nothing sent, COMMAND_ACK included ----------------------------------------

def gcs_command(command: int, param1: float):
    """A COMMAND_LONG from a GCS (sysid 255) to the autopilot, as decoded off the wire."""
    gcs = mavlink.MAVLink(None, srcSystem=255, srcComponent=190)
    frame = gcs.command_long_encode(1, 1, command, 0, param1, 0, 0, 0, 0, 0, 0).pack(gcs)
    return mavlink.MAVLink(None).parse_buffer(bytes(frame))[0]


def test_sitl_telemetry_loss_sends_no_command_ack_but_still_acts():
    """``--failure telemetry_loss@T:D`` is 'nothing sent for D s' (the downlink is lost), yet a flight
    termination received in it was answered by a COMMAND_ACK, so the bridge's no-ACK retries and the
    'link came back' resend were never exercised against the emulator. The command still acts."""
    emu = AutopilotEmulator(make_flight({}), [Failure.parse("telemetry_loss@0.5:1.0")])
    for _ in range(60):
        assert emu.step() == [] or emu.t_s < 0.5
    reply = emu.handle(gcs_command(mavlink.MAV_CMD_DO_FLIGHTTERMINATION, 1.0))
    assert reply == [], f"{len(reply)} frame(s) sent during the telemetry loss (0.5-1.5 s) at {emu.t_s:.2f} s"
    assert emu.terminated and emu.flight.cfg.failure.kind == "engine_out", "the uplink works: the command acts"
    for _ in range(100):
        emu.step()
    acks = decoded(emu.handle(gcs_command(mavlink.MAV_CMD_DO_FLIGHTTERMINATION, 1.0)), "COMMAND_ACK")
    assert [a.result for a in acks] == [mavlink.MAV_RESULT_ACCEPTED], f"after the loss ({emu.t_s:.2f} s): {acks}"


# -- one air mass: the emulated UAV flies in still air, the recovery physics may have a wind ---------------

def test_emulated_fire_keeps_the_uavs_airspeed_in_a_scenario_with_wind():
    """uav_open_300m_p20_wind (a 7 m/s wind along the flight direction at 300 m AGL, descent.wind_table): the
    flight emulator flies still air, so its 45.88 m/s is the speed through the air, but the fire handed it to
    the physics as ground speed and the UAV started at 38.88 m/s through the air (loads ~ V²: −28 %)."""
    from chute_recovery.plant_core import PlantCore, load_closed_loop_scenario
    from chute_sim.scenario import builtin_scenario_path

    core = PlantCore(load_closed_loop_scenario(builtin_scenario_path("uav_open_300m_p20_wind")), warm_up=False)
    core.step(2.0)
    s = core.inputs()
    core.fire()
    core.step(0.002)  # the wind at the UAV is set by the canopy plug-in on the first step
    u = core.sim.uav_state()
    assert u.airspeed_mps == pytest.approx(s.airspeed_mps, abs=0.05), (
        f"UAV airspeed at fire: physics {u.airspeed_mps:.2f} m/s vs the emulated UAV's {s.airspeed_mps:.2f} m/s "
        f"(0.05 m/s)")


def test_external_fire_from_airspeed_adds_the_scenarios_wind_ground_velocity_does_not():
    """The airspeed fallback is a speed through the air; the physics' vehicle speed is over the ground
    (+x = flight direction, the wind of descent.wind_*): in the wind scenario the fire must add the wind
    at the UAV's height to it, and leave a ground velocity as it is."""
    from chute_recovery.plant_core import PlantCore, load_closed_loop_scenario
    from chute_sim.scenario import builtin_scenario_path

    sc = load_closed_loop_scenario(builtin_scenario_path("uav_open_300m_p20_wind"))
    for north, want_air in ((NAN, 35.0), (35.0, 28.0)):  # airspeed fallback / ground velocity (tailwind 7 m/s)
        core = PlantCore(sc, warm_up=False, uav_source="external")
        tr = core.external
        tr.on_altitude(1.0, 1.0, 400.0, 300.0, 300.0, 0.0)
        eas = 35.0 * math.sqrt(air_density_kgpm3(400.0, tr.temperature_offset_k) / RHO0_KGPM3)  # TAS 35 m/s
        tr.on_velocity(1.0, 1.0, north, 0.0 if north == north else NAN, 0.0, NAN, eas)
        core.t_s = 1.0
        core.fire(1.0)
        core.step(0.002)
        u = core.sim.uav_state()
        assert u.airspeed_mps == pytest.approx(want_air, abs=0.05), (
            f"{core.fire_state.speed_source}: physics airspeed {u.airspeed_mps:.2f} m/s vs {want_air} m/s")


# -- one atmosphere: the flight section flies the scenario's hot or cold day -----------------------------

def test_the_flight_flies_the_scenarios_atmosphere_so_the_dynamic_pressure_at_fire_is_the_autopilots():
    """uav_open_300m_m40 (environment.temperature_offset_k = −55 K) without a flight temperature: the UAV
    flew an ISA day (45 m/s EAS = 45.9 m/s TAS) and the physics took that TAS into −55 K air, 24 % more
    dynamic pressure than the 45 m/s EAS the autopilot held (ISA+30 K: 9 % less)."""
    from chute_recovery.plant_core import PlantCore, load_closed_loop_scenario
    from chute_sim.scenario import builtin_scenario_path

    for name in ("uav_open_300m_m40", "uav_open_300m_p45"):
        sc = load_closed_loop_scenario(builtin_scenario_path(name))
        dt_k = sc.physics.environment["temperature_offset_k"]
        assert sc.flight.temperature_offset_k == dt_k, f"{name}: flight {sc.flight.temperature_offset_k} K vs {dt_k} K"
        core = PlantCore(sc, warm_up=False)
        core.step(2.0)
        core.fire()
        core.step(0.002)
        u = core.sim.uav_state()
        q, q_autopilot = 0.5 * air_density_kgpm3(u.altitude_m, dt_k) * u.airspeed_mps**2, 0.5 * RHO0_KGPM3 * 45.0**2
        assert q == pytest.approx(q_autopilot, rel=0.01), (
            f"{name}: dynamic pressure at fire {q:.0f} Pa vs 1/2 rho0 EAS^2 = {q_autopilot:.0f} Pa (1 %)")


def test_a_flight_temperature_other_than_the_environments_is_an_error_naming_both(tmp_path):
    from chute_recovery.plant_core import load_closed_loop_scenario
    from chute_sim.scenario import ScenarioError

    path = scenario_with_flight_temperature(tmp_path, "uav_open_300m_p45", 0.0)
    with pytest.raises(ScenarioError, match=r"flight.temperature_offset_k=0.0 .*environment.temperature_offset_k=30.0"):
        load_closed_loop_scenario(path)
    path = scenario_with_flight_temperature(tmp_path, "uav_open_300m_p45", 30)
    assert load_closed_loop_scenario(path).flight.temperature_offset_k == 30.0


def scenario_with_flight_temperature(tmp_path, name: str, dt_k: float):
    """The shipped scenario ``name`` with a flight section of its own temperature offset, as a file."""
    import yaml

    from chute_sim.scenario import builtin_scenario_path

    raw = yaml.safe_load(builtin_scenario_path(name).read_text())
    raw["flight"] = {"temperature_offset_k": dt_k}
    path = tmp_path / f"{name}_flight_{dt_k}.yaml"
    path.write_text(yaml.safe_dump(raw))
    return path


@pytest.mark.parametrize("text", ["spin@nan", "spin@inf", "telemetry_loss@5:nan", "telemetry_loss@5:-1", "free_fall@-inf"])
def test_sitl_failure_with_a_non_finite_time_is_an_error(text):
    """``chute_sitl --failure spin@nan`` was accepted and never spun (t >= NaN is false; make_flight sets the
    flight failure past FlightConfig's checks); ``telemetry_loss@5:nan`` was never silent."""
    with pytest.raises(ValueError, match=re.escape(text)):
        Failure.parse(text)


# -- the autopilot's throttle follows the commanded flight path, not the sink it is in ---------------------

def test_a_turn_at_the_lift_limit_does_not_idle_the_engine_while_below_the_commanded_height():
    """A 70° turn at 35 m/s EAS (the closed-loop cruise speed; the 1 g stall is 23 m/s, so C_L,max cannot give
    n = 2.92): the thrust law was drag + W sin(γ) + speed term with the *actual* γ, so once the UAV sank the
    engine went to idle (0 N from 5.85 s while 5+ m low and sinking) and it lost 160 m in 20 s (12 m/s sink).
    TECS sets the throttle from the demanded energy rate, i.e. the commanded γ: the engine now works and the
    UAV sags 42 m at most, recovering."""
    cfg = {"height_m": 300.0, "speed_mps": 35.0,
           "manoeuvres": [{"kind": "turn", "t_s": 1.0, "duration_s": 20.0, "bank_deg": 70.0}]}
    samples = FlightEmulator(FlightConfig.from_dict(cfg)).run(21.0)
    idle_low = [s.t_s for s in samples[1:] if s.height_agl_m < 295.0 and s.thrust_n == 0.0]
    assert idle_low == [], f"engine idle while more than 5 m below the commanded 300 m at t = {idle_low[:3]}... s"
    lowest = min(s.height_agl_m for s in samples)
    assert lowest > 240.0, f"lowest {lowest:.1f} m in a commanded level 70° turn at 35 m/s (limit 240 m; idle: 140 m)"
    assert samples[-1].height_agl_m > lowest + 3.0, "it climbs back towards 300 m"


def test_sitl_scenario_flies_the_environments_atmosphere_like_the_plant(tmp_path):
    """``chute_sitl --scenario`` read the flight section alone (load_flight_config), so with a −55 K
    scenario it flew an ISA day while a plant with the same file flies −55 K and converts the sitl's EAS
    at −55 K. Both now take the environment's offset, and both refuse a different flight one."""
    from chute_sim.flight import load_flight_config
    from chute_sim.scenario import builtin_scenario_path

    assert load_flight_config(builtin_scenario_path("uav_open_300m_m40")).temperature_offset_k == -55.0
    path = scenario_with_flight_temperature(tmp_path, "uav_open_300m_m40", 0.0)
    with pytest.raises(ValueError, match=r"flight.temperature_offset_k=0.0 .*environment.temperature_offset_k=-55.0"):
        load_flight_config(path)
