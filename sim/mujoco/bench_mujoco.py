"""MuJoCo's step rate on a model `phd_sim::export::mjcf` wrote: the sphere
held by the position actuators (the impedance law, in C) at a reference
pressed into the scene, and the same with the reference set from Python
every step (a 1 kHz control law outside the engine). Prints one JSON line.

usage: bench_mujoco.py MODEL.xml X Y Z [SECONDS]   (reference in metres)
"""

import json
import math
import sys
import time

import mujoco


def rate(step, seconds):
    """Steps per second of `step()` (which returns its step count), best of
    three windows of `seconds` / 3."""
    best = 0.0
    for _ in range(3):
        n, t0 = 0, time.perf_counter()
        while time.perf_counter() - t0 < seconds / 3:
            n += step()
        best = max(best, n / (time.perf_counter() - t0))
    return best


def main():
    path, ref = sys.argv[1], [float(v) for v in sys.argv[2:5]]
    seconds = float(sys.argv[5]) if len(sys.argv) > 5 else 3.0
    m = mujoco.MjModel.from_xml_path(path)
    d = mujoco.MjData(m)
    # Joint coordinates are offsets from the body's start position.
    start = m.body("tool").pos.copy()
    target = [r - s for r, s in zip(ref, start)]
    d.ctrl[:] = target
    mujoco.mj_step(m, d, nstep=2000)  # settle into the contacts
    contacts = int(d.ncon)

    def native():
        mujoco.mj_step(m, d, nstep=1000)
        return 1000

    tick = [0]

    def python_law():
        for _ in range(100):
            tick[0] += 1
            phase = 2.0 * math.pi * tick[0] * m.opt.timestep
            d.ctrl[0] = target[0] + 0.0005 * math.cos(phase)
            d.ctrl[1] = target[1] + 0.0005 * math.sin(phase)
            d.ctrl[2] = target[2]
            mujoco.mj_step(m, d)
        return 100

    out = {
        "mujoco": mujoco.__version__,
        "contacts": contacts,
        "native_steps_per_s": rate(native, seconds),
        "python_law_steps_per_s": rate(python_law, seconds),
        "contacts_after": int(d.ncon),
    }
    print(json.dumps(out))


if __name__ == "__main__":
    main()
