"""When a run replans, and when it keeps the motion it has (docs/replanning.md).

Two rules decide it, both from the map as it is now (never from the clock):

* **Only a lost free space triggers.** The rest of the motion was clear of the map
  when it was planned or last checked clear. A frame that only freed voxels
  (``ChangedRegion.added == 0``) cannot make it collide, so a collision seen after
  such frames alone is not a change of the scene (it is Kinect noise already judged,
  or the planner's reduced clearance near a noisy target) and triggers nothing:
  :class:`TriggerGate` opens only once a frame added an obstacle voxel since the rest
  was last clear, and a collision the run already judged (a failed replan that kept
  the old motion) triggers again only once it is :data:`DEEPER` m deeper.
* **A failed replan does not replace a valid motion.** When a replan fails while the
  old motion's rest only grazes the map (no deeper than ``graze`` m, the depth Kinect
  noise reaches) and its first contact is far enough ahead to stop before it later
  (:func:`old_motion_holds`), the robot keeps driving the old motion and looks again
  from closer; the failure is recorded (``action: kept_old``) and ends nothing.
"""

from __future__ import annotations

#: a kept old motion's first contact is at least this long after the robot could have
#: stopped, s (the next frames come every 0.2 s; one more replan then still has room)
KEEP_MARGIN = 1.0
#: a judged collision triggers again once the rest is this much deeper in the map, m
DEEPER = 0.01


class TriggerGate:
    """Whether the map lost free space since the rest of the motion was last clear.

    ``observe(region)`` after every fused frame, ``clear()`` when the rest is clear of
    the map (or a new motion was planned on it), ``judge(clearance)`` when a collision
    of that depth was answered by keeping the motion, ``triggers(clearance)`` to ask.
    """

    def __init__(self):
        self.open = False
        self.judged = None

    def triggers(self, clearance: float) -> bool:
        """True when a rest ``clearance`` m (below the trigger) from the map is news."""
        if not self.open:
            return False
        return self.judged is None or clearance < self.judged - DEEPER

    def judge(self, clearance: float) -> None:
        """A collision ``clearance`` m deep was answered; only a deeper one is news."""
        self.open, self.judged = False, float(clearance)

    def observe(self, region, heard: bool = False) -> None:
        """Note a fused frame's :class:`~wbmp.perception.incremental.ChangedRegion`, and
        whether the sonar ring ``heard`` a new obstacle since the last frame."""
        if heard or (region is not None and int(region.added) > 0):
            self.open = True

    def clear(self) -> None:
        """The rest of the motion is clear of the map as it is now."""
        self.open, self.judged = False, None


def old_motion_holds(clearance: float, t_first: float, t_now: float, stop_s: float, graze: float):
    """True when the old motion may go on after a failed replan.

    Parameters
    ----------
    clearance : float
        Smallest clearance (m) of the old motion's rest to the map now.
    t_first : float
        Time (s) of its first sample below the trigger clearance.
    t_now : float
        Time (s) of the frame that triggered.
    stop_s : float
        Time (s) a stop from ``t_now`` takes (a bound is enough).
    graze : float
        Depth (m) up to which a collision is a graze (the run's ``GRAZE_DEPTH``).
    """
    return clearance > -graze and t_first - t_now > stop_s + KEEP_MARGIN
