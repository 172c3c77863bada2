"""What each robot can lift (SPEC 9.8), as data: the gripper's opening, the payload, the reach.

Graspability (`drake_dcg.scene.graspability`), the planners and the docs read
these numbers; the SDF's finger joints must open at least `gripper_opening_m`.
"""
from __future__ import annotations

from dataclasses import dataclass

from drake_dcg.scene.schema import ROBOTS


@dataclass(frozen=True)
class RobotCapabilities:
    """gripper_opening_m: the widest the fingers open (m); payload_kg: the heaviest object it lifts;
    reach_top_m: the highest supporting-surface top it picks from or places on (m above the ground)."""

    robot: str
    gripper_opening_m: float
    payload_kg: float
    reach_top_m: float


CAPABILITIES = {
    "mobile_manipulator": RobotCapabilities("mobile_manipulator", gripper_opening_m=0.14, payload_kg=1.5,
                                            reach_top_m=0.9),
    "youbot": RobotCapabilities("youbot", gripper_opening_m=0.07, payload_kg=0.5, reach_top_m=0.45),
}


def capabilities(robot: str) -> RobotCapabilities:
    """The capabilities of `robot` (a ValueError naming the known robots otherwise)."""
    try:
        return CAPABILITIES[robot]
    except KeyError:
        raise ValueError(f"unknown robot {robot!r} (known: {', '.join(ROBOTS)})") from None
