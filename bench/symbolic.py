"""robodyn.symbolic against the plain route: deriving M, c and g of planar chains.

ours     : robodyn.symbolic.equations_of_motion on the chain's description (closed-form M from the planar
           structure, c from its Christoffel symbols, g from the potential; no simplify), from a cold sympy
           cache, median of 3 runs (bench._timing.median_time; every run clears sympy's cache).
baseline : sympy.physics.mechanics on the same chain (frames, particles / rigid bodies, Lagrangian,
           LagrangesMethod.form_lagranges_equations) followed by sympy.simplify of the mass matrix and the
           forcing vector, run once in a child process that is stopped after CAP seconds; a capped baseline is
           reported as the cap, so its ratio is a lower bound.

Targets: 2R under 1 s, 3R under 3 s, 4R under 15 s (limit_s). The case label also shows the size of the
results (sympy count_ops of M, c, g for ours; of M and forcing for the baseline) as a measure of readability.
Set ROBODYN_BENCH_SYMBOLIC_CAP (seconds, default 120) to change the cap.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import time

import sympy as sp
from sympy.core.cache import clear_cache

from ._timing import Row, median_time

CAP_S = float(os.environ.get("ROBODYN_BENCH_SYMBOLIC_CAP", "120"))

# (label, factory arguments, limit in seconds)
CASES = [
    ("2R, point masses", ("2r",), 1.0),
    ("3R, mid-link CoM + I_i", ("nr", 3), 3.0),
    ("4R, mid-link CoM + I_i", ("nr", 4), 15.0),
]


def _chain(spec):
    import robodyn.symbolic as rs

    if spec[0] == "2r":
        return rs.planar_2r()
    if spec[0] == "rp":
        return rs.rp_arm()
    return rs.planar_nr(spec[1], com=sp.Rational(1, 2), inertias=None)


def ours(spec):
    """Describe the chain and derive M, c, g from a cold cache; returns the Dynamics."""
    import robodyn.symbolic as rs

    clear_cache()
    return rs.equations_of_motion(_chain(spec))


def lagranges_method(chain, simplify: bool = True):
    """The plain route on a PlanarChain: sympy.physics.mechanics, LagrangesMethod, then simplify.

    Returns (M, forcing) with M ddq = forcing for tau = 0, i.e. forcing = -(c + g).
    """
    from sympy.physics.mechanics import (
        LagrangesMethod,
        Lagrangian,
        Particle,
        Point,
        ReferenceFrame,
        RigidBody,
        dynamicsymbols,
        inertia,
    )

    n = chain.n
    q = dynamicsymbols(f"theta1:{n + 1}")
    N = ReferenceFrame("N")
    O = Point("O")
    O.set_vel(N, 0)
    frame, joint, bodies = N, O, []
    for i, link in enumerate(chain.links):
        shift = 0
        if link.joint == "R":
            new = ReferenceFrame(f"A{i + 1}")
            new.orient_axis(frame, frame.z, q[i])
            frame = new
        else:
            shift = q[i]
        com = joint.locatenew(f"C{i + 1}", (shift + link.com) * frame.x)
        com.set_vel(N, com.pos_from(O).dt(N))
        if link.inertia == 0:
            body = Particle(f"P{i + 1}", com, link.mass)
        else:
            body = RigidBody(f"B{i + 1}", com, frame, link.mass, (inertia(frame, 0, 0, link.inertia), com))
        body.potential_energy = link.mass * chain.g * com.pos_from(O).dot(N.y)
        bodies.append(body)
        joint = joint.locatenew(f"J{i + 2}", (shift + link.length) * frame.x)
    lm = LagrangesMethod(Lagrangian(N, *bodies), q)
    lm.form_lagranges_equations()
    M, F = lm.mass_matrix, lm.forcing
    if simplify:
        M, F = sp.simplify(M), sp.simplify(F)
    return M, F


def _baseline_worker(spec, queue):
    t0 = time.perf_counter()
    M, F = lagranges_method(_chain(spec))
    queue.put((time.perf_counter() - t0, int(sp.count_ops(M) + sp.count_ops(F))))


def baseline(spec, cap_s: float = CAP_S):
    """(seconds, count_ops) of LagrangesMethod + simplify in a child process, or (None, None) past the cap."""
    ctx = mp.get_context("fork")
    queue = ctx.Queue()
    proc = ctx.Process(target=_baseline_worker, args=(spec, queue), daemon=True)
    proc.start()
    proc.join(cap_s)
    if proc.is_alive():
        proc.terminate()
        proc.join()
        return None, None
    return queue.get() if not queue.empty() else (None, None)


def _median_cold(spec) -> tuple[float, int]:
    """Median of 3 derivations, each from a cold sympy cache (median_time's warm-up runs are not counted)."""
    seconds = median_time(lambda: ours(spec), min_time=0.0, repeats=3)
    size = int(sum(sp.count_ops(x) for x in ours(spec)))
    return seconds, size


def run() -> list[Row]:
    import robodyn.symbolic  # noqa: F401  (import time is not part of the derivation)

    rows = []
    for label, spec, limit in CASES:
        ours_s, our_ops = _median_cold(spec)
        base_s, base_ops = baseline(spec)
        if base_s is None:
            name = f"LagrangesMethod+simplify (> {CAP_S:g} s cap)"
            base_s = CAP_S
            ops = f"ops {our_ops} vs -"
        else:
            name = "LagrangesMethod+simplify"
            ops = f"ops {our_ops} vs {base_ops}"
        rows.append(Row(f"symbolic M,c,g {label} ({ops})", ours_s, name, base_s, limit_s=limit))
    return rows


if __name__ == "__main__":
    from ._timing import fmt_time

    for row in run():
        ratio = "-" if row.ratio is None else f"{row.ratio:.1f}x"
        print(f"{row.case:70} {fmt_time(row.ours_s):>10} {row.baseline:40} {fmt_time(row.baseline_s):>10} "
              f"{ratio}")
