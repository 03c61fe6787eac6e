"""Revertible steps of the sandbox (issue 14 item 5): a mixin of :class:`skillgrade.sim.sandbox.SandBox`
implementing ``skillgrade.robot.interface.RevertibleContact``.

The simulated arm resolves the plate's motion and the sand's reaction together: it checkpoints the
box before a period's contact call and may restore it and step again with another motion. The
state is saved lazily, when the step begins, and only the blocks of cells a step can change.
"""

from __future__ import annotations

import math

import numpy as np

from skillgrade.world_model.tool import ToolGeometry, ToolPose


class Revertible:
    """``checkpoint`` / ``restore`` and the journal :meth:`SandBox.step` keeps under a checkpoint."""

    def checkpoint(self) -> object:
        """A token to :meth:`restore` the box to its state at the start of the next :meth:`step`.

        For the simulated arm, which resolves the plate's motion and the sand's reaction together
        (``skillgrade.robot.interface.RevertibleContact``): it checkpoints before a period's contact
        call, and may restore and step again with a shorter motion, as often as it needs. The
        state is saved lazily when the next :meth:`step` begins (what came before it in the period,
        such as a :meth:`release`, is not reverted): the scalar state and, of every ``(ny, nx[, k])``
        array attribute (found generically, so arrays added later are covered), the block of cells
        the step may change (the tool windows at the previous and the new pose, and ahead of them
        to the wall, where the heap is built; the whole arrays when the step begins a pass) and the region :meth:`_settle_pile` relaxes. The token covers
        one step: a second :meth:`step` without a restore in between ends it.
        """
        # Without a step, only lift_tool can change what a step would restore: the pose and the
        # books of the footprint.
        r0, r1, c0, c1 = self._footprint
        block = (slice(r0, r1), slice(c0, c1))
        token = _Checkpoint(
            {"_pose": self._pose, "_sub_pose": self._sub_pose, "_footprint": self._footprint, "_slip": self._slip},
            [(name, block, getattr(self, name)[block].copy()) for name in ("_contact", "_touched")],
        )
        self._checkpoint = token
        return token

    def restore(self, token: object) -> None:
        """Put the box back as it was when the step after :meth:`checkpoint` began (nothing to do
        if no step began). The token stays valid: the next :meth:`step` may be restored again."""
        if token is not getattr(self, "_checkpoint", None) or not isinstance(token, _Checkpoint):
            raise ValueError("not the current checkpoint of this sandbox (a second step ended it)")
        if token.step_state is None:
            for name, block, saved in token.lift_blocks:
                getattr(self, name)[block] = saved
        for name, block, saved in reversed(token.blocks):
            getattr(self, name)[block] = saved
        token.blocks.clear()
        if token.step_state is None:
            self._put_scalar_state(token.state, whole=False)
        else:
            self._put_scalar_state(token.step_state)
        token.step_state = None
        token.steps = 0

    def _arrays(self) -> list[tuple[str, np.ndarray]]:
        """Every ndarray attribute of the box over its grid, ``(ny, nx[, k])``."""
        shape = self.grid.shape
        return [(k, v) for k, v in vars(self).items() if isinstance(v, np.ndarray) and v.shape[:2] == shape]

    def _scalar_state(self) -> dict:
        """Every attribute but the grid arrays, by reference (their values are replaced, not changed
        in place), the generator's state, and the lengths of the ground-truth log's lists."""
        state = {
            k: (v.copy() if isinstance(v, np.ndarray) else v) for k, v in vars(self).items()
            if not (isinstance(v, np.ndarray) and v.shape[:2] == self.grid.shape)
            and k not in ("_rng", "ground_truth", "_checkpoint")
        }  # small arrays (the spill's block) are changed in place: copied
        state["_rng"] = self._rng.bit_generator.state
        state["ground_truth"] = {k: len(v) for k, v in vars(self.ground_truth).items() if isinstance(v, list)}
        return state

    def _put_scalar_state(self, state: dict, whole: bool = True) -> None:
        if whole:  # attributes set since (first uses of a lazily kept number) go again
            for k in [k for k in self._scalar_state() if k not in state]:
                delattr(self, k)
        for k, v in state.items():
            if k == "_rng":
                self._rng.bit_generator.state = v
            elif k == "ground_truth":
                for name, n in v.items():
                    del getattr(self.ground_truth, name)[n:]
            else:
                setattr(self, k, v)

    def _journal_step(self, pose: ToolPose, tool: ToolGeometry, n_sub: int) -> None:
        """Runs at the start of :meth:`step` (of ``n_sub`` sub-steps): under a checkpoint, save what
        the step may change."""
        token = getattr(self, "_checkpoint", None)
        if token is None:
            return
        if token.steps > 0:
            self._checkpoint = None  # a second step: the token has ended
            return
        token.steps = 1
        token.step_state = self._scalar_state()
        if not self._in_pass:
            block = (slice(None), slice(None))  # begin_pass rewrites whole arrays
        else:
            rows, cols = self._window(pose, tool)
            if self._pose is not None:
                pr, pc = self._window(self._pose, tool)
                rows = slice(min(rows.start, pr.start), max(rows.stop, pr.stop))
                cols = slice(min(cols.start, pc.start), max(cols.stop, pc.stop))
            r0, r1, c0, c1 = self._footprint  # lift_tool clears the books of the last footprint
            if r0 < r1 and c0 < c1:
                rows = slice(min(rows.start, r0), max(rows.stop, r1))
                cols = slice(min(cols.start, c0), max(cols.stop, c1))
            # The heap ahead: each sub-step's deposit reaches at most a slack past the heap's front
            # or its front edge (plate_pass.deposit_rows), and the heap's front moves with it.
            reach = max(cols.stop, self._heap_end + 1) + n_sub * self._heap_slack_cells
            if pose.psi_rad != 0.0 or (self._pose is not None and self._pose.psi_rad != 0.0):
                # a yawed plate's rows reach that far past their own fronts, which lie up to its width apart
                reach += math.ceil(tool.width_m / self.grid.cell_m)
            block = (rows, slice(cols.start, min(reach, self.grid.nx)))
        self._journal_block(block)

    def _journal_block(self, block: tuple[slice, slice]) -> None:
        """Under a checkpoint with a step begun, save ``block`` of every grid array."""
        token = getattr(self, "_checkpoint", None)
        if token is None or token.steps == 0:
            return
        for name, a in self._arrays():
            token.blocks.append((name, block, a[block].copy()))


class _Checkpoint:
    """A :meth:`SandBox.checkpoint` token: what a :meth:`SandBox.lift_tool` without a step would
    change (pose, footprint and its books), and, once the step after it began, the state then and
    the blocks of cells saved since (name, block, copy)."""

    def __init__(self, state: dict, lift_blocks: list) -> None:
        self.state = state
        self.lift_blocks = lift_blocks
        self.step_state: dict | None = None
        self.blocks: list[tuple[str, tuple[slice, slice], np.ndarray]] = []
        self.steps = 0
