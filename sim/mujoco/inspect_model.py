"""Loads an MJCF file with MuJoCo and prints its geoms as JSON: name, type,
world position and rotation, size, and for meshes the world vertices, so
that tests can compare them with the scene they were exported from.

usage: inspect_model.py MODEL.xml
"""

import json
import sys

import mujoco
import numpy as np


def main():
    m = mujoco.MjModel.from_xml_path(sys.argv[1])
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    geoms = []
    for i in range(m.ngeom):
        g = m.geom(i)
        pos = d.geom_xpos[i]
        rot = d.geom_xmat[i].reshape(3, 3)
        entry = {
            "name": g.name,
            "type": mujoco.mjtGeom(int(g.type[0])).name,
            "pos": pos.tolist(),
            "rot": rot.tolist(),
            "size": g.size.tolist(),
            "friction": g.friction.tolist(),
        }
        if int(g.type[0]) == mujoco.mjtGeom.mjGEOM_MESH:
            mesh = int(g.dataid[0])
            a, n = m.mesh_vertadr[mesh], m.mesh_vertnum[mesh]
            local = m.mesh_vert[a : a + n].astype(float)
            entry["vertices"] = (local @ rot.T + pos).tolist()
        geoms.append(entry)
    print(json.dumps({"mujoco": mujoco.__version__, "timestep": m.opt.timestep, "geoms": geoms}))


if __name__ == "__main__":
    main()
