"""Feasibility plan of a task (issue 16): what the declared material, tool and box allow at best.

Tree-free and simulator-free, so it runs on a real setup: it reads only the task's declarations
(material parameters, grid cell, tool geometry, grading angle rules, box and initial surface),
never the simulator's state.

- :mod:`~skillgrade.planning.stable_projection`: the least-squares projection of the desired
  profile onto the profiles the material holds (slope limits); its PE is the PE floor, a lower
  bound on every run's PE, 0 where the material holds the target;
- :mod:`~skillgrade.planning.material_envelope` and :mod:`~skillgrade.planning.tool_envelope`: the
  lowest surfaces at or above the desired profile that the material holds and the plate can
  leave (reported stretches and figures, not bounds: a run may end partly below the target);
- :mod:`~skillgrade.planning.budget`: the material to move against the room for it;
- :mod:`~skillgrade.planning.plan`: the plan, its floor and figures, and the working target the
  tree's ``retarget`` recovery grades to on a stretch the material cannot hold
  (:meth:`~skillgrade.planning.plan.FeasibilityPlan.working_target`).
"""

from skillgrade.planning.plan import FeasibilityPlan, plan_task

__all__ = ["FeasibilityPlan", "plan_task"]
