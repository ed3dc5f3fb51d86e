"""What the plan does with a wheelset: :class:`Action`, the five kinds, most urgent first.

The planner decides an :class:`Action` per wheelset and keeps it (``FleetPlan.actions``); the text
``plan.csv`` shows is :meth:`Action.text`. :func:`action_kind` reads a kind back from such a text, for
tables read from ``plan.csv`` only.
"""

from __future__ import annotations

import enum

__all__ = ["Action", "ACTIONS", "action_kind"]


class Action(enum.StrEnum):
    """What the plan does with a wheelset, most urgent first; the value is the text ``plan.csv`` shows.

    A member is a ``str`` equal to its text, so ``plan["recommended_action"] == Action.KEEP`` compares
    the CSV's column with it directly.
    """

    REPLACE = "replace"
    UNSCHEDULED = "unscheduled turning"
    DEEPER = "turn at next scheduled turning"
    LEVEL = "change speed level"
    KEEP = "keep"

    def text(self, target_mm: float) -> str:
        """The action as ``plan.csv`` writes it: a deeper turning names its target diameter [mm]."""
        return f"{self.value} to {target_mm:.2f} mm" if self is Action.DEEPER else self.value


#: The actions' texts, most urgent first (:class:`Action`).
ACTIONS = tuple(a.value for a in Action)


def action_kind(action: str) -> str:
    """The kind of an action text read from a plan table ("turn at next scheduled turning to 912.75 mm"
    -> "turn at next scheduled turning"): one of :data:`ACTIONS`.

    For a table read back from ``plan.csv``; the planner itself keeps the kinds (:attr:`FleetPlan.actions`)
    and never reads them from the text."""
    text = str(action)
    return Action.DEEPER.value if text.startswith(Action.DEEPER.value) else text
