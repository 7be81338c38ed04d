"""The autopilot's time since boot (MAVLink time_boot_ms): when a smaller value is a reboot, not a re-sent message.

One rule for the bridge's duplicate/order check (``mavlink.convert.BootClock``) and the trigger's backlog check
(``trigger_logic._AutopilotClock``).
"""

from __future__ import annotations

#: ArduPilot and PX4 reset time_boot_ms to 0 on a reboot: a time since boot that fits into the silence since the
#: last timed message (+ 1 s of transport and start-up jitter) is from a new boot.
REBOOT_SLACK_S = 1.0
#: Refusals on the autopilot's time lasting this long in a row start a new timeline (the clock stepped, or one
#: corrupt time was accepted): a refusal never silences a stream for longer (data_loss needs 5 s).
RESYNC_S = 1.0


def is_reboot(boot_s: float, last_boot_s: float, silence_s: float) -> bool:
    """``boot_s`` (s since boot) below the last accepted ``last_boot_s`` is a reboot when it fits into the
    ``silence_s`` since that message plus :data:`REBOOT_SLACK_S`; otherwise it is a re-sent or reordered one."""
    return boot_s < last_boot_s and boot_s <= silence_s + REBOOT_SLACK_S
