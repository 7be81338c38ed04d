"""``recovery_command``: send a MAV_CMD_DO_PARACHUTE-style command on ``/recovery/command``.

Example: ``ros2 run chute_recovery recovery_command release --source operator``. Exits 1 without
sending when no subscriber (trigger) is matched within ``--wait-subscribers`` seconds. When the suite
runs on sim time (``/clock``), add ``--ros-args -p use_sim_time:=true`` so the command is stamped
with the suite's clock.
"""

from __future__ import annotations

import argparse
import sys
import time

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node

from chute_msgs.msg import RecoveryCommand
from chute_recovery.qos import RELIABLE
from chute_recovery.ros_util import spin_once_or_shutdown

ACTIONS = {"disable": RecoveryCommand.DISABLE, "enable": RecoveryCommand.ENABLE, "release": RecoveryCommand.RELEASE}


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``recovery_command`` executable."""
    parser = argparse.ArgumentParser(prog="recovery_command", description=__doc__)
    parser.add_argument("action", choices=sorted(ACTIONS))
    parser.add_argument("--source", default="operator")
    parser.add_argument("--repeat", type=int, default=1, help="send N times (each one counted by receivers)")
    parser.add_argument("--wait-subscribers", type=float, default=5.0, help="seconds to wait for a subscriber")
    parser.add_argument("--topic", default="/recovery/command")
    args = parser.parse_args(rclpy.utilities.remove_ros_args(sys.argv if argv is None else argv)[1:])

    rclpy.init(args=sys.argv if argv is None else argv)
    node = Node("recovery_command")
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    pub = node.create_publisher(RecoveryCommand, args.topic, RELIABLE)
    sent = 0
    try:
        deadline = time.monotonic() + args.wait_subscribers
        while pub.get_subscription_count() == 0 and time.monotonic() < deadline:
            spin_once_or_shutdown(executor, 0.05)
        if pub.get_subscription_count() == 0:  # a volatile reliable message with no reader is lost: not "sent"
            print(f"recovery_command: {args.action} NOT sent: it reached no subscriber on {args.topic} "
                  f"within {args.wait_subscribers} s (is the trigger running, on this ROS_DOMAIN_ID?)", file=sys.stderr)
            return 1
        # with `--ros-args -p use_sim_time:=true` the stamp is /clock time: wait for the first /clock
        # (a trigger on sim time refuses a command stamped with wall time as too old or in the future)
        while node.get_clock().now().nanoseconds == 0 and time.monotonic() < deadline + 5.0:
            spin_once_or_shutdown(executor, 0.05)
        for _ in range(args.repeat):
            msg = RecoveryCommand()
            msg.header.stamp = node.get_clock().now().to_msg()
            msg.action = ACTIONS[args.action]
            msg.source = args.source
            pub.publish(msg)
            sent += 1
            spin_once_or_shutdown(executor, 0.01)
        print(f"sent {args.repeat} x {args.action} on {args.topic}", flush=True)
        # give the reliable writer time to deliver before the process goes
        end = time.monotonic() + 0.5
        while time.monotonic() < end:
            spin_once_or_shutdown(executor, 0.05)
    except (KeyboardInterrupt, ExternalShutdownException):
        print(f"recovery_command: interrupted after sending {sent} of {args.repeat}", file=sys.stderr)
        return 130
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
