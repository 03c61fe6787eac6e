"""The simulated sandbox: a two-layer height map cut, carried and relaxed by the plate (DESIGN §4).

State: on a regular grid over the box floor (``GridSpec``, box frame of
``skillgrade.world_model.heightmap``), each cell holds the top of its **intact** material and the
thickness of **loose** (disturbed) material on it, both in metres; the surface is their sum. Loose
and intact material share one bulk density, so volume is mass; what the plate compacts leaves the
surface but not the column (``compacted_m``, counted in the mass). The walls have a height, the rim
``box_height_m``, and no width: what stands above the rim in the cells along the walls spills out
of the box (:mod:`skillgrade.sim.spill`, after every step and, alternating with the relaxation,
at the end of a pass), counted in ``spilled_volume_m3``, the box's one spill ledger. Every other
operation but :meth:`SandBox.release` (material the tool lets out, counted in ``added_volume_m3``)
moves material between cells, so the material in the box plus what spilled equals what was filled
plus what was released, to round-off.

One physics sub-step, the plate advancing at most half a cell (DESIGN §4 steps 1-5):

1. **Rasterise** the plate's underside over its footprint (``ToolPose.lower_surface_height``).
2. **Cut** material above the underside, loose first, then intact.
3. **Deposit** the cut volume, per row, as loose material just ahead of the contact, never beside
   or behind the plate, in a heap built at the repose angle (:mod:`skillgrade.sim.plate_pass`): the
   pile grows along the pass and what
   it sheds sideways lies as windrows beside the track (paper Sec. V-A.1: the largest peak at the
   profile end comes from the increased accumulation).
   A yawed plate (``ToolPose.psi_rad``, issue 15) has a rotated footprint, taken row by row, and
   past Coulomb's sliding condition the pile it carries slides along it towards its trailing end
   and off it, into a windrow beside the track (:mod:`skillgrade.sim.side_cast`), counted in
   ``cast_volume_m3``.
4. **Relax** a window around the tool (``relax_sweeps_per_substep`` sweeps,
   each ended by the x sub-sweeps of ``X_FINISH``; cells under the plate are held by it;
   :mod:`skillgrade.sim.loose_flow`) and, every ``failure_interval_s``, fail intact
   faces above their stable height (:mod:`skillgrade.sim.intact_failure`). ``end_pass`` relaxes the
   box to convergence, sweeping only where something still moves (:mod:`skillgrade.sim.relax`).
5. **Force** on the plate from the cut depth (wedge), the pressed material (sinkage) and the pile
   (:mod:`skillgrade.sim.forces`), at the step's end state.

Steps 1-4 and the sums behind step 5 run as one compiled call (:mod:`skillgrade.sim.substep`, numba
kernels that reproduce the NumPy code they replaced, kept as the tests' oracle); the force laws
are evaluated here on its scalars.

What the plate cuts and what it presses and compacts is argued in :mod:`skillgrade.sim.plate_cut`.

The loose layer carries origin tags (:mod:`skillgrade.sim.tracer`): per cell, how much of it the
plate pushed, how much failed from intact and how much slid this pass, and from which x; every
step that moves loose material carries them, conserved like the mass, and they never change the
physics. The ground-truth log (:mod:`skillgrade.sim.events`) derives the collapses and the
accumulation shifts of each pass from them (paper Sec. V-B), and records the pile mass at every
step; it is for evaluation only.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from skillgrade.sim.events import AccumulationRecord, EventThresholds, GroundTruthLog, pass_events
from skillgrade.sim.forces import (
    ContactForce, ForceBreakdown, bekker_constants, plate_force_from_load, wedge_and_drag, wedge_length_factor,
)
from skillgrade.sim.footprint import plate_spans, tool_window
from skillgrade.sim.materials import Material
from skillgrade.sim.plate_pass import release_ahead
from skillgrade.sim.intact_failure import fail_intact
from skillgrade.sim.checkpoint import Revertible
from skillgrade.sim.box_readout import BoxReadout
from skillgrade.sim.box_relax import Relaxation
from skillgrade.sim.pile_settling import PileSettling
from skillgrade.sim.side_cast import force_turn_rad, side_flow_per_advance, turned
from skillgrade.sim.spill import new_changed_box
from skillgrade.sim.substep import plate_substep
from skillgrade.sim.tracer import new_tags
from skillgrade.world_model.heightmap import GridSpec
from skillgrade.world_model.tool import ToolGeometry, ToolPose


#: The x sub-sweeps (both parities) that end every sweep of the tool window. The sub-step lays the
#: heap at rest along x (plate_pass.deposit_rows), but one sweep of the window, its sub-sweeps in
#: shuffled order, moves material out of the band's edge rows sideways at alternate columns and
#: leaves an odd-even sawtooth along x there: in the default task the heap front's slopes had a p95
#: of 56 deg against a 40 deg repose angle. Two x sub-sweeps after it relax those pairs (p95 40 deg);
#: the exchange is symmetric, so no direction is favoured, and the pass's end relaxes everything.
X_FINISH = (0, 1)

#: Yaw (rad) below which the plate is square: at 1 mrad its ends stand 0.075 mm (3 % of a 2.5 mm
#: cell) off square, less than the arm's tracking error, and the square plate's block arithmetic
#: (bit for bit the one before issue 15) applies.
YAW_SQUARE_RAD = 1e-3

#: An empty block of cells ``(r0, r1, c0, c1)``.
_NO_BLOCK = (0, 0, 0, 0)



class SandBox(BoxReadout, Relaxation, PileSettling, Revertible):
    """A closed box of granular material on a height-map grid.

    Args:
        material: the material parameters (``skillgrade.sim.materials.PRESETS`` or overridden).
        grid: the grid over the box floor (box frame); e.g. ``GridSpec.covering(0.85, 0.66, 0.0025)``.
        box_height_m: wall height (m); material may not be filled above it.
        seed: seeds the sweep-order generator of the relaxation (deterministic for a seed).
        relax_sweeps_per_substep: loose-flow sweeps in the tool window per physics sub-step.
        window_ahead_m: extent of the relaxation window ahead of the plate (m).
        window_margin_m: extent of the window beside and behind the plate (m).
        event_thresholds: what the ground-truth log counts as a collapse or an accumulation shift.
        tol_m: relaxation dead band (m); 10 um over a 2.5 mm cell bounds the slope error to 0.2 deg.
        failure_interval_s: simulated time between intact-failure checks in the tool window (s);
            a collapse takes about this long to develop, and the check is the costliest part.
    """

    def __init__(
        self,
        material: Material,
        grid: GridSpec,
        box_height_m: float = 0.25,
        seed: int = 0,
        *,
        relax_sweeps_per_substep: int = 1,
        window_ahead_m: float = 0.10,
        window_margin_m: float = 0.03,
        event_thresholds: EventThresholds = EventThresholds(),
        tol_m: float = 1e-5,
        failure_interval_s: float = 0.1,
    ) -> None:
        self.material = material
        self.grid = grid
        self.box_height_m = float(box_height_m)
        self.relax_sweeps_per_substep = int(relax_sweeps_per_substep)
        self.window_ahead_m = float(window_ahead_m)
        self.window_margin_m = float(window_margin_m)
        self.event_thresholds = event_thresholds
        self.tol_m = float(tol_m)
        self.failure_interval_s = float(failure_interval_s)
        self._next_failure_s = 0.0
        self._rng = np.random.default_rng(seed)
        self._tan_repose = math.tan(material.repose_angle_rad)
        self._xc = grid.x_centres_m
        self._yc = np.ascontiguousarray(grid.y_centres_m, dtype=float)
        shape = grid.shape
        self._intact = np.zeros(shape)
        self._loose = np.zeros(shape)
        self._peak = np.zeros(shape)  # surface when the cell came under the plate (m): cut depth
        self._ref = np.zeros(shape)  # sinkage reference: what the underside can press (m)
        self._plastic = np.zeros(shape)  # plastic sinkage reached in this contact (m)
        self._dense = np.zeros(shape)  # volume compaction took out of each column, as a thickness (m)
        self._contact = np.zeros(shape, dtype=bool)  # under the plate's footprint now
        self._touched = np.zeros(shape, dtype=bool)  # touched by the underside in this contact
        self._graded = np.zeros(shape, dtype=bool)  # left behind by the trailing edge this pass
        self._tags = new_tags(shape)  # origin tags of the loose layer this pass (sim/tracer.py)
        self._graded_tags = new_tags(shape)  # the tags as the trailing edge left each graded cell
        self._pre_pass = np.zeros(shape)
        self._scratch = np.zeros(shape)  # the relaxation's surface in the tool window (m)
        #: The window's reach ahead of the plate in cells: how far past the heap's front (or the
        #: window) a sub-step's deposit may reach (a sub-step moves the plate half a cell, its heap's
        #: front a few cells at most), and how far a yawed plate's skewed window reaches past each
        #: row's front (sim/substep.py), which reaches ``_margin_cells`` behind it.
        self._heap_slack_cells = int(math.ceil(self.window_ahead_m / grid.cell_m))
        self._margin_cells = int(math.ceil(self.window_margin_m / grid.cell_m))
        self._heap_end = -1  # the furthest column this pass's heap reached
        self._slip = 0.0  # friction mobilised along x, in [-1, 1] (Janosi-Hanamoto, see step)
        self._bekker = bekker_constants(material)
        self._wedge_k = wedge_length_factor(material)
        self._pose: ToolPose | None = None
        self._sub_pose: ToolPose | None = None
        self._footprint = _NO_BLOCK  # the cells under the plate (rows, columns, ends exclusive)
        self._worked_rows: slice | None = None  # the band of the track the plate last worked
        self._worked_length_m = 0.0  # the length (m) of the plate that worked it
        self._in_pass = False
        self.iteration = 0
        self.time_s = 0.0
        self.last_breakdown: ForceBreakdown | None = None
        self.ground_truth = GroundTruthLog()
        self.added_volume_m3 = 0.0  # released into the box since the last fill (m^3)
        self.spilled_volume_m3 = 0.0  # spilled over the rim since the last fill (m^3): the spill ledger
        self.cast_volume_m3 = 0.0  # cast off a yawed plate's trailing end since the last fill (m^3)
        self._spill_box = new_changed_box()

    # ------------------------------------------------------------------ state
    def fill(self, surface_z_m: np.ndarray | float, loose_m: np.ndarray | float = 0.0) -> None:
        """Set the material: intact up to ``surface_z_m`` (m) plus ``loose_m`` (m) of loose on top.

        Both broadcast to the grid's ``(ny, nx)``; heights must lie within ``[0, box_height_m]``.
        Resets the books: ``added_volume_m3`` and ``spilled_volume_m3``.
        """
        z = np.broadcast_to(np.asarray(surface_z_m, dtype=float), self.grid.shape).copy()
        loose = np.broadcast_to(np.asarray(loose_m, dtype=float), self.grid.shape).copy()
        if not (np.all(np.isfinite(z)) and np.all(z >= 0) and np.all(loose >= 0)):
            raise ValueError("surface and loose heights must be finite and non-negative")
        if np.any(z + loose > self.box_height_m + 1e-12):
            raise ValueError(f"material above the box walls ({self.box_height_m} m)")
        self._intact[:] = z
        self._loose[:] = loose
        self._dense[:] = 0.0
        self._tags[:] = 0.0
        self._pre_pass[:] = z + loose
        self.added_volume_m3 = 0.0
        self.spilled_volume_m3 = 0.0
        self.cast_volume_m3 = 0.0
        self.lift_tool()

    def release(self, pose: ToolPose, tool: ToolGeometry, volume_m3: float) -> None:
        """Material released from the tool (m^3) lands as loose material over the plate's width in
        the cells just ahead of its front edge, where the plate will spread it; the relaxation
        shapes the heap. The box is then no longer closed: ``added_volume_m3`` counts what entered."""
        if volume_m3 < 0:
            raise ValueError("volume_m3 must not be negative")
        if volume_m3 > 0:
            release_ahead(self._loose, self.grid, pose, tool, volume_m3, self._tags)
            self.added_volume_m3 += float(volume_m3)

    # ------------------------------------------------------------------ passes
    def begin_pass(self, iteration: int) -> None:
        """Start pass ``iteration``: snapshot the surface for the pile and shift bookkeeping."""
        self.iteration = int(iteration)
        self._pre_pass[:] = self._intact + self._loose
        self._graded[:] = False
        self._tags[:] = 0.0  # what lies at rest now is in place
        self._heap_end = -1
        self._in_pass = True
        self.lift_tool()

    def end_pass(self, max_sweeps: int = 20000) -> None:
        """Lift the tool, relax the whole box to convergence and log the pass's events.

        The box outside the region the tool disturbed was already at rest, and :meth:`relax` only
        keeps sweeping where something moved, so this costs what the disturbed region needs.
        """
        self.lift_tool()
        self.relax(max_sweeps=max_sweeps)
        if self._in_pass:
            collapses, shifts = pass_events(
                self.iteration, self.grid, self._tags, self._graded, self._graded_tags, self._worked_rows,
                self._worked_length_m, self.event_thresholds,
            )
            self.ground_truth.collapses += collapses
            self.ground_truth.accumulation_shifts += shifts
        self._in_pass = False

    def lift_tool(self) -> None:
        """The tool leaves the material: the pile stays where it is, the next step starts afresh."""
        if self._pose is None and self._sub_pose is None:
            return  # already lifted, the books already clear (the simulator asks every cycle in free air)
        self._pose = None
        self._sub_pose = None
        self._slip = 0.0
        self._footprint = _NO_BLOCK
        self._contact[:] = False
        self._touched[:] = False

    def _order(self) -> np.ndarray:
        return self._rng.permutation(8)

    # ------------------------------------------------------------------ tool
    def step(self, pose: ToolPose, tool: ToolGeometry, dt_s: float) -> ContactForce:
        """Move the plate from its previous pose to ``pose`` over ``dt_s`` (s); force ON the tool (N).

        The motion is interpolated linearly in (x, y, z, theta, psi) in sub-steps that move the plate
        (its ends, for the yaw) by at most half a cell; a yaw within ``YAW_SQUARE_RAD`` is square.
        The returned force is the one at the end state (the last sub-step), so the same end state
        reads the same force however the motion was split. Without a previous
        pose (first call, after ``lift_tool``) the plate is placed at ``pose`` in one sub-step.
        Friction is mobilised by displacement, not by speed (Janosi & Hanamoto): each sub-step's
        advance along x moves the mobilised share ``slip`` by ``advance / shear_slip_m`` within
        [-1, 1]. The plate's sliding friction takes that share with its sign, the pile's drag only
        its positive part (a pile is pushed, never pulled): a plate that stops keeps the friction it
        mobilised (static), one that backs off by ``shear_slip_m`` releases it, and a reversal
        changes the force gradually, not at once.
        """
        if dt_s < 0:
            raise ValueError("dt_s must not be negative")
        if pose.psi_rad != 0.0 and abs(pose.psi_rad) < YAW_SQUARE_RAD:
            pose = replace(pose, psi_rad=0.0)
        prev = self._pose
        dx = self.grid.cell_m
        if prev is None:
            n_sub, prev = 1, pose
        else:
            travel = max(
                abs(pose.x_m - prev.x_m),
                abs(pose.y_m - prev.y_m),
                abs(pose.z_m - prev.z_m),
                tool.length_m * abs(pose.theta_rad - prev.theta_rad),
                tool.width_m / 2 * abs(pose.psi_rad - prev.psi_rad),
            )
            n_sub = max(1, int(math.ceil(travel / (0.5 * dx))))
        self._journal_step(pose, tool, n_sub)
        if not self._in_pass:
            self.begin_pass(self.iteration)
        breakdown = None
        for k in range(1, n_sub + 1):
            advance = (pose.x_m - prev.x_m) / n_sub
            self._slip = min(max(self._slip + advance / self.material.shear_slip_m, -1.0), 1.0)
            breakdown = self._substep(prev.toward(pose, k / n_sub), tool, self._slip, advance)
        total = breakdown.total
        self._pose = pose
        self.time_s += dt_s
        if self._window_at_wall(pose, tool):
            self._spill()  # the wall ring: 2 (nx + ny) cells; only the window's cells changed
        if total.magnitude_n > 0:  # for the pass's ground truth
            self._worked_rows = slice(self._footprint[0], self._footprint[1])
            self._worked_length_m = tool.length_m
        if self.time_s >= self._next_failure_s:
            self._fail_window(pose, tool)
            self._next_failure_s = self.time_s + self.failure_interval_s
        self._settle_pile(pose, tool)
        self.last_breakdown = breakdown
        pile = breakdown.pile_mass_kg if breakdown is not None else 0.0
        self.ground_truth.accumulation.append(
            AccumulationRecord(self.iteration, self.time_s, pose.x_m, pile)
        )
        return total

    def _window(self, pose: ToolPose, tool: ToolGeometry) -> tuple[slice, slice]:
        return tool_window(self.grid, pose, tool, self.window_ahead_m, self.window_margin_m)

    def _substep(self, pose: ToolPose, tool: ToolGeometry, slip: float, advance_m: float = 0.0) -> ForceBreakdown:
        """One sub-step at ``pose``; ``slip`` in [-1, 1] is the friction mobilised along x (+1: full
        sliding friction against +x travel), the pile's drag only for positive slip; ``advance_m``
        (m) the sub-step's advance along x, which moves a yawed plate's pile along it
        (:mod:`skillgrade.sim.side_cast`)."""
        g = self.grid
        cell = g.cell_m
        m = self.material
        theta = min(max(pose.theta_rad, 0.0), math.pi / 2)
        psi = pose.psi_rad
        reach = tool.length_m * math.cos(theta)
        r0, r1, first_cols, last_cols = plate_spans(g, pose, tool.width_m, reach)
        lateral = side_flow_per_advance(psi, m.tool_friction_angle_rad) * max(advance_m, 0.0)
        wr, wc = self._window(pose, tool)
        tan_theta = math.tan(min(theta, math.pi / 2 - 1e-9))
        last = self._sub_pose
        if last is None:
            dz_last = dtan_last = 0.0
        else:
            dz_last = pose.z_m - last.z_m
            dtan_last = tan_theta - math.tan(min(max(last.theta_rad, 0.0), math.pi / 2 - 1e-9))
        self._sub_pose = pose
        # Pressure-sinkage only below the repose line through the cutting edge (module docstring).
        conf_k = max(self._tan_repose - math.tan(min(theta, 1.5)), 0.0)
        orders = np.empty((self.relax_sweeps_per_substep, 8 + len(X_FINISH)), dtype=np.int64)
        for k in range(self.relax_sweeps_per_substep):
            orders[k, :8] = self._order()
            orders[k, 8:] = X_FINISH
        front = int(last_cols.max())
        depth, touching, pile, normal, n_cells, over_wedge, beyond, heap_end, cast = plate_substep(
            self._intact, self._loose, self._tags, self._peak, self._ref, self._plastic, self._dense,
            self._contact, self._touched,
            self._graded, self._graded_tags, self._pre_pass, self._scratch, self._xc, self._yc,
            wr.start, wr.stop, wc.start, wc.stop, *self._footprint, r0, r1, first_cols, last_cols,
            pose.x_m, pose.y_m, pose.x_m + reach, pose.z_m, tan_theta, math.cos(psi), math.sin(psi),
            last is not None, dz_last, dtan_last, conf_k,
            m.compaction_strain, tool.length_m, orders, cell, self._tan_repose, self.tol_m,
            self._heap_end, self._heap_slack_cells,
            min(abs(lateral) / cell, 1.0), 1 if lateral >= 0 else -1, self._margin_cells,
            self._heap_slack_cells,
            max(math.cos(theta), 1e-3), tool.width_m, *self._bekker, self._wedge_k,
        )
        self._footprint = (r0, r1, int(first_cols.min()), front + 1)
        self._heap_end = max(self._heap_end, heap_end)
        self.cast_volume_m3 += cast * g.cell_area_m2
        pile_kg = pile * (m.bulk_density_kg_m3 * g.cell_area_m2)
        plate, area = plate_force_from_load(normal, n_cells, theta, cell, m, slip, psi)
        in_contact = depth > 0 or touching  # pushing its pile counts too
        if not in_contact:
            return ForceBreakdown(plate, ContactForce(), ContactForce(), area, depth, pile_kg)
        swept = tool.width_m if psi == 0.0 else tool.width_m * math.cos(psi)  # the width it cuts
        wedge, drag = wedge_and_drag(theta, depth, over_wedge, beyond, cell, m, swept, max(slip, 0.0), tool.length_m)
        turn = force_turn_rad(psi, m.tool_friction_angle_rad)
        return ForceBreakdown(plate, turned(wedge, turn), turned(drag, turn), area, depth, pile_kg)

    def _fail_window(self, pose: ToolPose, tool: ToolGeometry) -> None:
        win = self._window(pose, tool)
        m = self.material
        fail_intact(
            self._intact[win], self._loose[win], self.grid.cell_m, self._tan_repose,
            m.cohesion_pa, m.friction_angle_rad, m.unit_weight_n_m3, ~self._contact[win], self.tol_m,
            tags=self._tags[win], x_m=self._xc[win[1]],
        )

