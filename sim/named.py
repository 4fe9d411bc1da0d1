"""Read and drive the simulation by name, the way dm_control's ``Physics.named`` does."""

from __future__ import annotations

import mujoco
import numpy as np


def flex_id(model: mujoco.MjModel, name: str) -> int:
    """Index of the flex called ``name``; KeyError when there is none."""
    i = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_FLEX, name)
    if i < 0:
        raise KeyError(f"no flex named {name!r}")
    return int(i)


class Named:
    """Named access to one (model, data) pair: joint positions and velocities, body positions,
    equality targets and constraint forces."""

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData):
        self.model = model
        self.data = data

    def qpos_adr(self, joint: str) -> int:
        return int(self.model.jnt_qposadr[self.model.joint(joint).id])

    def dof_adr(self, joint: str) -> int:
        return int(self.model.jnt_dofadr[self.model.joint(joint).id])

    def qpos(self, joint: str) -> float:
        """Position of a slide (m) or hinge (rad) joint."""
        return float(self.data.qpos[self.qpos_adr(joint)])

    def set_qpos(self, joint: str, value) -> None:
        adr = self.qpos_adr(joint)
        v = np.atleast_1d(np.asarray(value, dtype=float))
        self.data.qpos[adr : adr + len(v)] = v

    def body_dofs(self, body: str) -> np.ndarray:
        """The dof indices of a body's own joints."""
        b = self.model.body(body).id
        start, count = int(self.model.body_dofadr[b]), int(self.model.body_dofnum[b])
        return np.arange(start, start + count) if start >= 0 else np.arange(0)

    def xpos(self, body: str) -> np.ndarray:
        return self.data.xpos[self.model.body(body).id].copy()

    def eq_id(self, name: str) -> int:
        return int(self.model.eq(name).id)

    def set_target(self, equality: str, value: float) -> None:
        """Target of a joint equality ``q = polycoef[0]`` (m or rad from the straight reference)."""
        self.model.eq_data[self.eq_id(equality), 0] = float(value)

    def target(self, equality: str) -> float:
        return float(self.model.eq_data[self.eq_id(equality), 0])

    def eq_force(self, equality: str) -> np.ndarray:
        """Constraint force of an equality's rows (N or N m; for a joint equality the generalised
        force it applies to its joint)."""
        d = self.data
        eid = self.eq_id(equality)
        rows = (d.efc_type[: d.nefc] == mujoco.mjtConstraint.mjCNSTR_EQUALITY) & (d.efc_id[: d.nefc] == eid)
        return d.efc_force[: d.nefc][rows].copy()

    def flex_vertices(self, flex: str) -> np.ndarray:
        """World positions (N, 3) of a flex's vertices (m)."""
        f = flex_id(self.model, flex)
        adr, num = int(self.model.flex_vertadr[f]), int(self.model.flex_vertnum[f])
        return self.data.flexvert_xpos[adr : adr + num].copy()

    def flex_edge_strain(self, flex: str) -> np.ndarray:
        """Relative stretch of a flex's edges against their reference lengths."""
        f = flex_id(self.model, flex)
        adr, num = int(self.model.flex_edgeadr[f]), int(self.model.flex_edgenum[f])
        L0 = self.model.flexedge_length0[adr : adr + num]
        return self.data.flexedge_length[adr : adr + num] / L0 - 1.0
