"""Feasibility plan of a task (issue 16): what the declared material, tool and box allow at best.

Tree-free and simulator-free, so it runs on a real setup: it reads only the task's declarations
(material parameters, tool geometry, grading angle rules, box and initial surface), never the
simulator's state. :mod:`~skillgrade.planning.material_envelope` and
:mod:`~skillgrade.planning.tool_envelope` give the lowest surfaces the material holds and the plate
can leave, :mod:`~skillgrade.planning.budget` the material to move against the room for it, and
:mod:`~skillgrade.planning.plan` combines them into the PE floor: the best PE of a surface at or
above the desired profile that the material holds and the plate can leave (a surface that falls
below the desired line, as a collapsing face does, can read lower: see ``plan``).
"""

from skillgrade.planning.plan import FeasibilityPlan, plan_task

__all__ = ["FeasibilityPlan", "plan_task"]
