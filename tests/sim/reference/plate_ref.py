"""The plate's sub-step as it was in NumPy (commit 92db362), the oracle of its numba kernels, with
the contact physics of issue 14 written in NumPy beside it: plastic sinkage under Wong's unloading
line, compaction instead of the cut within it, the capped bearing with Vesic's factors, drag only
mobilised by slip (Janosi-Hanamoto).

Kept verbatim, apart from names: :class:`ReferenceSandBox` is a :class:`SandBox` whose sub-step is
the old vectorised one (rasterise, books, reference, sinkage, cut, deposit, pile, forces), so a
test can drive both boxes through the same poses and compare every layer and force. The
relaxation sweep inside it is the package's: it has its own oracle (``loose_flow_ref``).

The tracer (issue 13, :mod:`skillgrade.sim.tracer`) is added in NumPy: the tags of the cells the
trailing edge grades are kept, the cut takes its share of each cell's tags and the deposit lays the
row's PUSHED material down at the row's mean origin (:func:`take_cut_ref`,
:func:`tests.sim.reference.deposit_ref.deposit_ahead_ref`).
"""

from __future__ import annotations

import math

import numpy as np

from skillgrade.sim.earthmoving import WedgeForce, _BETAS, _table
from skillgrade.sim.forces import ContactForce, ForceBreakdown, drag_force, wedge_force
from skillgrade.sim.materials import Material
from skillgrade.sim.plate_contact import bearing_factors, bekker_pressure_pa
from skillgrade.sim.footprint import band, column
from skillgrade.sim.loose_flow import relax_loose_sweep
from skillgrade.sim.sandbox import X_FINISH, SandBox
from skillgrade.sim.tracer import MOMENT, PUSHED
from tests.sim.reference.deposit_ref import deposit_ahead_ref
from skillgrade.world_model.tool import ToolGeometry, ToolPose


class ReferenceSandBox(SandBox):
    """A sandbox whose plate sub-step is today's NumPy code."""

    def _substep(self, pose: ToolPose, tool: ToolGeometry, slip: float, advance_m: float = 0.0) -> ForceBreakdown:
        """The numpy sub-step of commit 92db362, with issue 14's plastic sinkage and compaction: the
        square plate only (a yawed one has its own oracles, ``tests/sim/reference/side_cast_ref.py``)."""
        assert pose.psi_rad == 0.0, "the block oracle is the square plate's"
        g = self.grid
        cell = g.cell_m
        theta = min(max(pose.theta_rad, 0.0), math.pi / 2)
        reach = tool.length_m * math.cos(theta)
        rows = band(g, pose.y_m, tool.width_m)
        c_lo = column(g, pose.x_m)
        c_hi = column(g, pose.x_m + reach)
        win = self._window(pose, tool)
        wr, wc = win
        intact, loose = self._intact[win], self._loose[win]
        tags, x_w = self._tags[win], self._xc[wc]
        # Footprint block inside the window (relative indices).
        br = slice(rows.start - wr.start, rows.stop - wr.start)
        bc = slice(c_lo - wc.start, c_hi + 1 - wc.start)

        # Plate underside at each footprint column: the footprint point nearest the cell centre.
        xs = np.minimum(np.maximum(self._xc[c_lo : c_hi + 1], pose.x_m), pose.x_m + reach)
        zp = pose.z_m + (xs - pose.x_m) * math.tan(min(theta, math.pi / 2 - 1e-9))
        np.maximum(zp, 0.0, out=zp)  # the box floor stops the plate

        # Cells leaving the footprint: behind the trailing edge they are graded (those a lifted
        # plate leaves beneath it are not: the pile it leaves there was dropped, not graded).
        contact = self._contact[win]
        leaving = contact.copy()
        leaving[br, bc] = False
        if leaving.any():
            touched = self._touched[win]
            graded_now = leaving & touched & (self._xc[wc] < pose.x_m)[None, :]
            self._graded[win] |= graded_now
            np.copyto(self._graded_tags[win], tags, where=graded_now[..., None])
            touched &= ~leaving
        # The reference surface is the one a cell had when it came under the plate; what the plate
        # itself deposits into its gap afterwards travels with it and does not raise it.
        # Material above the pre-pass surface is this pass's pile: pushed, not run over, so it is
        # left out of the reference (its resistance is the drag and the wedge's surcharge).
        peak = self._peak[win]
        ent_b = ~contact[br, bc]  # entering the footprint
        h = intact[br, bc] + loose[br, bc]
        # A graded cell met again (the plate backing off) keeps the surface it first came under with.
        np.copyto(peak[br, bc], np.minimum(h, self._pre_pass[win][br, bc]), where=ent_b & ~self._graded[win][br, bc])
        contact[:] = False
        contact[br, bc] = True

        touching = h >= zp - 1e-9
        # Sinkage reference: a cell entering the footprint under the plate can be pressed from its
        # surface down; where the surface stands above the plate as the cell enters (the front
        # edge slicing into a pile or a bank), the part above the plate is cut, not pressed, so
        # the reference starts at the plate.
        ref_b = self._ref[win][br, bc]
        np.copyto(ref_b, np.minimum(peak[br, bc], zp[None, :]), where=ent_b)
        last = self._sub_pose
        if last is not None:
            # The plate coming down (angle drop or descent, beyond what the advance alone does)
            # onto the pile it carries compacts that pile: its reference rises by the descent into
            # material still there (so coming back down onto a surface it pressed before, after a
            # lift, is a reload to the same sinkage, not a new one), never above it (paper Fig. 6).
            t_old = math.tan(min(max(last.theta_rad, 0.0), math.pi / 2 - 1e-9))
            t_new = math.tan(min(theta, math.pi / 2 - 1e-9))
            descent = -((pose.z_m - last.z_m) + (xs - pose.x_m) * (t_new - t_old))
            if descent.max() > 0:
                pk = ref_b
                pile = touching & (h > pk) & ~ent_b
                press = np.minimum(np.maximum(descent, 0.0)[None, :], h - zp[None, :])
                np.minimum(pk + press, h, out=pk, where=pile)
        self._sub_pose = pose
        # Pressure-sinkage only where the plate presses material it cannot cut away: below the
        # repose line through the cutting edge. A plate steeper than the repose angle leaves the
        # material under it free to slide off along its own repose face (the boundary wedge carries
        # the cut); a flatter plate (low angle, an angle drop at a summit) confines it (paper Fig. 6).
        conf = (xs - pose.x_m) * max(self._tan_repose - math.tan(min(theta, 1.5)), 0.0)
        reach = np.minimum(ref_b - zp[None, :], conf[None, :])
        plastic = self._plastic[win][br, bc]
        plastic[ent_b] = 0.0
        self._touched[win][br, bc] |= touching

        # Compaction, then the cut: loose first, then intact.
        over = np.maximum(h - zp, 0.0)
        lb, ib = loose[br, bc], intact[br, bc]
        room = self.material.compaction_strain * (lb + np.minimum(ib, tool.length_m)) - plastic
        pressing = (over > 0) & (reach > plastic)
        compact = np.where(pressing, np.minimum(np.minimum(over, reach - plastic), np.maximum(room, 0.0)), 0.0)
        plastic += compact
        c_loose = np.minimum(compact, lb)
        squeezed = c_loose > 0
        share = np.where(squeezed, c_loose / np.where(squeezed, lb, 1.0), 0.0)
        tags_b = tags[br, bc]
        tags_b -= tags_b * share[..., None]
        c_intact = np.minimum(compact - c_loose, ib)
        lb -= c_loose
        ib -= c_intact
        self._dense[win][br, bc] += c_loose + c_intact
        over = np.where(compact > 0, over - (c_loose + c_intact), over)
        from_loose = np.minimum(over, lb)
        from_intact = np.minimum(over - from_loose, ib)  # round-off must not dig below zero
        moment_rows = take_cut_ref(tags[br, bc], from_loose, lb, from_intact, x_w[bc]).sum(axis=1)
        lb -= from_loose
        ib -= from_intact
        vol_rows = (from_loose + from_intact).sum(axis=1)  # per row, in metres x cells

        # Cut depth at the cutting edge (trailing column) for the wedge.
        depth = float(np.mean(np.maximum(peak[br, bc][:, 0] - pose.z_m, 0.0)))

        ahead_cells = max(self._heap_end, c_hi) - c_hi + self._heap_slack_cells
        if vol_rows.any():
            # The heap may reach the box's wall, past the window: the rows to the wall.
            to_wall = (wr, slice(wc.start, g.nx))
            furthest = deposit_ahead_ref(
                self._intact[to_wall], self._loose[to_wall], br, bc, zp, vol_rows, cell, self._tan_repose,
                (ahead_cells - 0.5) * cell, self._tags[to_wall], moment_rows,
            )
            if furthest >= 0:
                self._heap_end = max(self._heap_end, wc.start + furthest)

        # Relax the window with the footprint held by the plate.
        for _ in range(self.relax_sweeps_per_substep):
            relax_loose_sweep(
                intact, loose, cell, self._tan_repose, np.concatenate([self._order(), X_FINISH]), tol_m=self.tol_m,
                held=(br, bc), tags=tags, x_m=x_w,
            )

        # Pile: material above the pre-pass surface ahead of the cutting edge, in the band, to the wall.
        band_rows, ahead = slice(rows.start, rows.stop), slice(c_lo, min(max(wc.stop, c_hi + 1 + ahead_cells), g.nx))
        rise = (self._intact[band_rows, ahead] + self._loose[band_rows, ahead]) - self._pre_pass[band_rows, ahead]
        np.maximum(rise, 0.0, out=rise)
        rho_a = self.material.bulk_density_kg_m3 * g.cell_area_m2
        pile_kg = float(rise.sum()) * rho_a
        in_contact = depth > 0 or bool(touching.any())  # pushing its pile counts too
        plate, area = plate_contact_force_ref(reach, plastic, theta, cell, self.material, tool.width_m, slip)
        wedge, drag = (
            cut_and_pile_forces_ref(theta, depth, rise, cell, self.material, tool.width_m, max(slip, 0.0), tool.length_m)
            if in_contact else (ContactForce(), ContactForce())
        )
        # The footprint's books as the kernel sub-step keeps them (the pile's settling holds it).
        self._footprint = (rows.start, rows.stop, c_lo, c_hi + 1)
        return ForceBreakdown(plate, wedge, drag, area, depth, pile_kg)


def take_cut_ref(
    tags: np.ndarray, from_loose: np.ndarray, loose_before: np.ndarray, from_intact: np.ndarray, x: np.ndarray
) -> np.ndarray:
    """The cut's share ``from_loose / loose_before`` of each cell's tags leaves them (in place on the
    ``(rows, cols, 6)`` view ``tags``); returns the first moment (m^2) of each cell's cut as PUSHED:
    what was PUSHED keeps its moment, the rest (and the intact cut) gets the column's ``x`` (m)."""
    cutting = from_loose > 0
    f = np.where(cutting, from_loose / np.where(cutting, loose_before, 1.0), 0.0)
    pushed = tags[..., PUSHED] * f
    taken = tags * f[..., None]
    tags -= taken
    moment = from_intact * x[None, :]
    moment = np.where(cutting, moment + taken[..., MOMENT + PUSHED], moment)
    return np.where(cutting, moment + np.maximum(from_loose - pushed, 0.0) * x[None, :], moment)


def plate_contact_force_ref(
    penetration_m: np.ndarray,
    plastic_m: np.ndarray,
    theta_rad: float,
    cell_m: float,
    material: Material,
    width_m: float,
    travel_sign: float = 1.0,
) -> tuple[ContactForce, float]:
    """Bekker/bearing force (N) on the plate from each footprint cell's penetration and plastic
    sinkage (m): the virgin pressure at the plastic sinkage, capped by the bearing capacity with
    Vesic's shape and load-inclination factors, less Wong's unloading line.

    Returns:
        The force and the contact area along the plate (m^2).
    """
    patch = (plastic_m > 0) & (penetration_m > 0)
    n_patch = int(np.count_nonzero(patch))
    if n_patch == 0:
        return ContactForce(), 0.0
    cos_t = max(math.cos(theta_rad), 1e-3)
    rows = max(int(np.count_nonzero(patch.any(axis=1))), 1)
    # Contact length along the plate, and Bekker's b = smaller patch dimension.
    length_m = n_patch / rows * cell_m / cos_t
    b, l = min(width_m, length_m), max(width_m, length_m)
    phi = material.friction_angle_rad
    n_c, n_q, n_gamma = bearing_factors(phi)
    ratio = b / l
    m = (2 + ratio) / (1 + ratio)
    tan_d = math.tan(material.tool_friction_angle_rad)
    i_q, i_gamma = (1 - tan_d) ** m, (1 - tan_d) ** (m + 1)
    i_c = i_q - (1 - i_q) / (n_c * math.tan(phi))
    cap = (
        material.cohesion_pa * n_c * (1 + ratio * n_q / n_c) * max(i_c, 0.0)
        + 0.5 * material.unit_weight_n_m3 * b * n_gamma * (1 - 0.4 * ratio) * i_gamma
    )
    pressed = plastic_m > 0
    z_u = plastic_m[pressed]
    virgin = bekker_pressure_pa(z_u, b, material.bekker_n, material.bekker_kc, material.bekker_kphi, cap)
    k_u = material.unload_k0 + material.unload_au * z_u
    p = virgin - k_u * np.maximum(z_u - penetration_m[pressed], 0.0)
    p = p[p > 0]
    if p.size == 0:
        return ContactForce(), 0.0
    area_cell = cell_m * cell_m / cos_t
    normal = float(p.sum()) * area_cell
    area = p.size * area_cell
    s, c = math.sin(theta_rad), math.cos(theta_rad)
    tangential = normal * tan_d + material.adhesion_pa * area
    fx = -normal * s - travel_sign * tangential * c
    fz = normal * c - travel_sign * tangential * s
    return ContactForce(fx, 0.0, fz), area


def cut_and_pile_forces_ref(
    theta_rad: float, depth_m: float, rise_m: np.ndarray, cell_m: float, material: Material,
    width_m: float, travel_sign: float = 1.0, plate_length_m: float = math.inf,
) -> tuple[ContactForce, ContactForce]:
    """The wedge (with the pile over it as surcharge) and the drag of the pile beyond it (N).

    ``rise_m`` is the pile: material above the pre-pass surface from the cutting edge forward,
    rows of the tool's band by columns of ``cell_m`` (m). The wedge is about
    ``d (cot psi + cot(45 deg - phi/2))`` long; only the pile beyond it slides on the ground as a
    body (DESIGN §4): what lies over the wedge is its surcharge already, and counting it twice
    would double its weight.
    """
    psi, phi = material.repose_angle_rad, material.friction_angle_rad
    wedge_length = depth_m * (1 / math.tan(psi) + 1 / math.tan(math.pi / 4 - phi / 2))
    nw = max(1, int(math.ceil(wedge_length / cell_m)))
    surcharge = float(rise_m[:, :nw].mean()) * material.unit_weight_n_m3
    wedge = wedge_force(theta_rad, depth_m, width_m, material, surcharge, plate_length_m)
    beyond_kg = float(rise_m[:, nw:].sum()) * (material.bulk_density_kg_m3 * (cell_m * cell_m))
    return wedge, drag_force(beyond_kg, material, travel_sign)


def mckyes_force_ref(
    alpha_rad: float,
    delta_rad: float,
    phi_rad: float,
    depth_m: float,
    width_m: float,
    unit_weight_n_m3: float,
    cohesion_pa: float = 0.0,
    adhesion_pa: float = 0.0,
    surcharge_pa: float = 0.0,
) -> WedgeForce:
    """Minimum-resistance McKyes wedge force on a blade (N), failure angle minimised.

    Args:
        alpha_rad: rake angle (rad), face to horizontal; may exceed pi/2 (overhanging face).
        delta_rad: soil-blade friction angle (rad).
        phi_rad: soil internal friction angle (rad).
        depth_m: cutting depth d (m).
        width_m: blade width w (m).
        unit_weight_n_m3: gamma = rho g (N/m^3).
        cohesion_pa, adhesion_pa: c and c_a (Pa).
        surcharge_pa: q on the soil surface over the wedge (Pa).
    """
    if depth_m <= 0 or width_m <= 0:
        return WedgeForce(0.0, math.nan, 0.0, 0.0)

    idx, ng, nc, na, nq = _table(float(alpha_rad), float(delta_rad), float(phi_rad))
    if idx.size == 0:
        return WedgeForce(math.inf, math.nan, math.inf, math.inf)
    f = width_m * (
        (unit_weight_n_m3 * depth_m**2) * ng
        + (cohesion_pa * depth_m) * nc
        + (adhesion_pa * depth_m) * na
        + (surcharge_pa * depth_m) * nq
    )
    # Non-physical factors (negative) mean the mechanism is not admissible at that beta.
    f[f <= 0] = np.inf
    j = int(np.argmin(f))
    force, beta = float(f[j]), float(_BETAS[idx[j]])
    if not math.isfinite(force):
        return WedgeForce(math.inf, math.nan, math.inf, math.inf)
    return WedgeForce(
        force,
        beta,
        force * math.sin(alpha_rad + delta_rad),
        force * math.cos(alpha_rad + delta_rad),
    )
