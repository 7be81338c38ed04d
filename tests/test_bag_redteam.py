"""Red-team findings on bag replay: each test states the defect it guards (observed vs expected)."""

from __future__ import annotations

import json
import time

import pytest
from bag_helpers import T0_NS, synthetic_bag

from chute_recovery.bag import BagWriter
from chute_recovery.bag.schema import message_definition

pytestmark = pytest.mark.ros

OLD_HASH = "RIHS01_" + "2" * 64  # a TrainState recorded before a field was added


def sim_time_recorder(nodes, bag):
    """A recorder process on use_sim_time writing every topic to ``bag``, once it is recording."""
    rec = nodes.start("recorder", "--all", "-o", str(bag), "--ros-args", "-p", "use_sim_time:=true")
    nodes.wait_for_output(rec, "recording to")
    return rec


def recorded_after_stop(rec, ros, bag, topics):
    """Close the publishing helper, SIGINT the recorder, and read ``topics`` back from its bag."""
    import signal

    from chute_recovery.bag.api import read_messages

    ros.close()
    rec.send_signal(signal.SIGINT)
    rec.wait(20)
    return list(read_messages(bag, topics=topics))


def test_player_refuses_a_topic_whose_recorded_definition_differs_from_the_installed_one(nodes, ros_domain, tmp_path):
    """A bag whose TrainState was recorded with another definition (here: one field fewer, its bytes 8 shorter):
    the player published all 3 messages as the installed TrainState and exited 0; a loads node fed that bag
    took none of them and logged nothing (0 tensions, silent). Expected: the topic is not played, with an error
    naming it and both type hashes, and listed as skipped; the other topics play."""
    bag = tmp_path / "b"
    counts = synthetic_bag(bag, duration_s=0.5, rate_hz=20.0)
    mixed = tmp_path / "mixed"
    from chute_recovery.bag.api import read_messages
    from rclpy.serialization import serialize_message

    from chute_msgs.msg import TrainState

    old_def = message_definition("chute_msgs/msg/TrainState").replace("float64 vehicle_attachment_peak_time_s\n", "")
    with BagWriter(mixed) as w:
        w.add_topic("/uav/state", "chute_msgs/msg/UavState")
        w.add_topic("/plant/train", "chute_msgs/msg/TrainState", schema_text=old_def, type_description_hash=OLD_HASH)
        for m in read_messages(bag, topics=["/uav/state"], decode=None):
            w.write(m.topic, m.msg, m.log_time_ns)
        for i in range(3):
            w.write("/plant/train", serialize_message(TrainState(phase="deploying"))[:-8], T0_NS + i * 10**8)
    play = nodes.run("chute_bag", "play", str(mixed), "--rate", "10", timeout=60)
    out = play.stdout + play.stderr
    summary = json.loads([line for line in play.stdout.splitlines() if line.startswith("{")][-1])
    assert "/plant/train" not in summary["published"] or summary["published"]["/plant/train"] == 0, (
        f"published {summary['published']}: a TrainState recorded with another definition went out as the "
        "installed type")
    assert summary["published"].get("/uav/state") == counts["/uav/state"], summary
    assert "not playing /plant/train" in out and OLD_HASH in out, out
    assert summary.get("skipped") == ["/plant/train"], summary


def test_chute_recovery_up_record_without_wait_parameters_records_the_start(ros_env, tmp_path):
    """``chute-recovery up --record`` with the plant's defaults (wait_for_subscribers_s 0) started the plant's
    clock before the recorder had matched: a 7 s loc_300m run recorded 347 of 351 /plant/uav (reliable) and
    346 of 351 /uav/attitude, silently (the committed bags: 499 of 501). A recording bring-up must hold the
    plant until the recorder is subscribed: the reliable plant topics are then complete."""
    import subprocess
    from collections import Counter

    from rosproc import ROOT, installed_executable

    from chute_recovery.bag.api import read_messages

    bag = tmp_path / "bag"
    scenario = ROOT / "ros2_ws/src/chute_recovery/scenarios/loc_300m.yaml"
    cmd = [str(installed_executable("chute-recovery")), "up", "--record", str(bag),
           "-p", f"plant.scenario:={scenario}", "-p", "plant.duration_s:=3.0"]
    run = subprocess.run(cmd, env=ros_env, capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]
    counts, diagnostics = Counter(), []
    for m in read_messages(bag):
        counts[m.topic] += 1
        if m.topic == "/plant/diagnostics":
            diagnostics.append(m.msg)
    published = dict(zip(diagnostics[-1].published_topics, diagnostics[-1].published_counts))
    for topic in ("/plant/uav", "/plant/ratings"):
        assert counts[topic] == published[topic], f"{topic}: recorded {counts[topic]} of {published[topic]} published"
    assert counts["/uav/attitude"] >= 0.99 * published["/uav/attitude"], (counts["/uav/attitude"], published)


def test_recording_bring_up_waits_for_the_recorder_unless_told_otherwise(tmp_path):
    from chute_recovery.bringup import recording_start_overrides, select_nodes

    suite = select_nodes(["recorder"], [])
    assert recording_start_overrides(suite, [], None) == [
        "plant.wait_for_subscribers_s:=30.0", "plant.wait_for_subscriber_count:=2"]
    assert recording_start_overrides(suite, ["plant.wait_for_subscribers_s:=0.0"], None) == [
        "plant.wait_for_subscriber_count:=2"], "the operator's own value is kept"
    params = tmp_path / "p.yaml"
    params.write_text("plant:\n  ros__parameters:\n    wait_for_subscriber_count: 3\n")
    assert recording_start_overrides(suite, [], params) == ["plant.wait_for_subscribers_s:=30.0"]
    no_loads = select_nodes(["recorder"], ["loads"])
    assert recording_start_overrides(no_loads, [], None)[-1] == "plant.wait_for_subscriber_count:=1"
    assert recording_start_overrides(select_nodes(["recorder"], ["plant"]), [], None) == []


def test_recorder_with_use_sim_time_discovers_topics_before_any_clock(nodes, ros_domain, tmp_path):
    """``chute-recovery up --record --use-sim-time -p plant.pacing:=fast``: the recorder's topic discovery ran on
    a ROS timer of the node clock, i.e. /clock, which the plant only starts once its subscribers are there: the
    plant waited 30 s for the recorder, then ran its 9 s in 0.3 s, and the bag held 0 /plant/* messages. The
    recorder must discover (and record) topics that appear while no /clock is published."""
    from bag_helpers import RosHelper, wait_for_text

    from chute_msgs.msg import UavState

    bag = tmp_path / "b"
    rec = sim_time_recorder(nodes, bag)
    ros = RosHelper("late_publisher")
    pub = ros.node.create_publisher(UavState, "/rt_probe", 10)
    wait_for_text(lambda: nodes.output(rec), "subscribed /rt_probe", 10.0)
    deadline = time.monotonic() + 5.0
    while pub.get_subscription_count() == 0 and time.monotonic() < deadline:
        time.sleep(0.05)
    for i in range(5):
        pub.publish(UavState(x_m=float(i)))
        time.sleep(0.05)
    time.sleep(1.0)
    got = [m.msg.x_m for m in recorded_after_stop(rec, ros, bag, ["/rt_probe"])]
    assert got == [0.0, 1.0, 2.0, 3.0, 4.0], got


def test_recorder_on_sim_time_never_logs_time_zero(nodes, ros_domain, tmp_path):
    """A recorder on ``use_sim_time`` logged every message received before the first /clock at log time 0 (the
    plant's latched /plant/ratings, the trigger's status, /rosout): ``chute-recovery up --record --use-sim-time
    -p plant.pacing:=fast`` made a bag starting in 1970, 'Duration: 1797080251.742s', which ``chute-bag play``
    then waited 56 years in. Messages from before the clock must be logged at the clock's first time; with no
    /clock at all, at their wall-clock reception."""
    from bag_helpers import RosHelper, wait_for_text
    from rosgraph_msgs.msg import Clock

    from chute_msgs.msg import FireEvent, UavState
    from chute_recovery.qos import LATCHED

    def record(bag, clock_s):
        rec = sim_time_recorder(nodes, bag)
        ros = RosHelper("sim_time_publisher")
        latched = ros.node.create_publisher(FireEvent, "/rt_latched", LATCHED)
        latched.publish(FireEvent(reason="before_clock"))
        probe = ros.node.create_publisher(UavState, "/rt_probe", 10)
        clock = ros.node.create_publisher(Clock, "/clock", 10)
        wait_for_text(lambda: nodes.output(rec), "subscribed /rt_probe", 10.0)
        wait_for_text(lambda: nodes.output(rec), "subscribed /rt_latched", 10.0)
        time.sleep(0.5)
        probe.publish(UavState(x_m=-1.0))  # also before the clock
        time.sleep(0.3)
        if clock_s is not None:
            for i in range(5):
                c = Clock()
                c.clock.sec = clock_s + i
                clock.publish(c)
                time.sleep(0.1)
                probe.publish(UavState(x_m=float(i)))
                time.sleep(0.1)
        time.sleep(0.5)
        return {m.topic + (f":{m.msg.x_m}" if m.topic == "/rt_probe" else ""): m.log_time_ns
                for m in recorded_after_stop(rec, ros, bag, ["/rt_latched", "/rt_probe"])}

    wall_ns = time.time_ns()
    got = record(tmp_path / "with_clock", 5000)
    assert "/rt_latched" in got and "/rt_probe:-1.0" in got, got
    assert min(got.values()) >= 5000 * 10**9 and max(got.values()) < 5010 * 10**9, (
        f"log times {got}: expected all within the bag's clock, 5000..5010 s")
    got = record(tmp_path / "no_clock", None)
    assert got and all(abs(t - wall_ns) < 120 * 10**9 for t in got.values()), (
        f"log times {got}: no /clock, expected wall-clock times near {wall_ns}")
