"""Simulation (energy, integrator order, torque inputs) and batching (batched calls equal per-state calls)."""

import numpy as np
import pytest
from randchains import chain as random_chain
from randchains import state

import robodyn as rd


def test_rk4_conserves_energy_of_unactuated_ur5():
    ur5 = rd.robots.ur5()
    traj = rd.simulate(ur5, np.zeros(6), np.zeros(6), np.zeros(6), dt=0.01, steps=300)
    assert traj.t[-1] == pytest.approx(3.0)
    assert np.ptp(traj.energy) < 1e-3
    assert np.ptp(traj.theta[:, 1]) > 0.5  # it really fell: energy moved between P and K


def test_energy_drift_ranks_the_integrators_and_symplectic_euler_stays_bounded():
    pendulum = rd.robots.planar_nr(1)
    drift, late_growth = {}, {}
    for name in ("euler", "semi_implicit_euler", "rk4"):
        tr = rd.simulate(pendulum, [-1.2], [0.0], [0.0], dt=0.01, steps=2000, integrator=name)
        err = np.abs(tr.energy - tr.energy[0])
        drift[name] = err.max()
        late_growth[name] = err[1000:].max() / err[:1000].max()
    assert drift["rk4"] < drift["semi_implicit_euler"] < drift["euler"]
    assert late_growth["semi_implicit_euler"] < 1.5  # bounded oscillation
    assert late_growth["euler"] > 1.5  # explicit Euler keeps pumping energy in


@pytest.mark.parametrize("integrator,order", [("euler", 1), ("semi_implicit_euler", 1), ("rk4", 4)])
def test_integrators_converge_at_their_order(integrator, order):
    arm = rd.robots.planar_2r()
    T = 0.4
    ref = rd.simulate(arm, [0.5, 0.5], [0.0, 1.0], [0.0, 0.0], dt=T / 2000, steps=2000).theta[-1]
    errs = []
    for steps in (20, 40):
        th = rd.simulate(arm, [0.5, 0.5], [0.0, 1.0], [0.0, 0.0], dt=T / steps, steps=steps,
                         integrator=integrator).theta[-1]
        errs.append(np.abs(th - ref).max())
    measured = np.log2(errs[0] / errs[1])
    assert abs(measured - order) < 0.35, measured


def test_constant_scheduled_and_callable_torques_give_the_same_motion():
    arm = rd.robots.planar_2r()
    tau = np.array([0.3, -0.2])
    a = rd.simulate(arm, [0.1, 0.2], [0, 0], tau, dt=0.01, steps=50)
    b = rd.simulate(arm, [0.1, 0.2], [0, 0], np.tile(tau, (50, 1)), dt=0.01, steps=50)
    c = rd.simulate(arm, [0.1, 0.2], [0, 0], lambda t, q, dq: tau, dt=0.01, steps=50)
    np.testing.assert_allclose(a.theta, b.theta, atol=1e-14)
    np.testing.assert_allclose(a.theta, c.theta, atol=1e-14)


def test_gravity_compensating_feedback_holds_the_arm_still():
    arm = rd.robots.planar_2r()
    q0 = np.array([0.3, 0.9])
    tr = rd.simulate(arm, q0, [0, 0], lambda t, q, dq: rd.gravity_forces(arm, q), dt=0.01, steps=100)
    np.testing.assert_allclose(tr.theta[-1], q0, atol=1e-9)


def test_simulate_runs_a_batch_of_robots_at_once():
    arm = rd.robots.planar_2r()
    q0 = np.array([[0.1, 0.2], [0.5, -0.4], [1.0, 1.0]])
    batch = rd.simulate(arm, q0, np.zeros_like(q0), [0.0, 0.0], dt=0.01, steps=30)
    assert batch.theta.shape == (31, 3, 2) and batch.energy.shape == (31, 3)
    for k in range(3):
        one = rd.simulate(arm, q0[k], [0, 0], [0.0, 0.0], dt=0.01, steps=30)
        np.testing.assert_allclose(batch.theta[:, k], one.theta, atol=1e-13)


@pytest.mark.parametrize("N", [5, 60])  # below and above the structure-of-arrays kernel's threshold
@pytest.mark.parametrize("seed", range(3))
def test_batched_calls_equal_per_state_calls(seed, N):
    chain = random_chain(seed) if seed else rd.robots.ur5()
    rng = np.random.default_rng(seed)
    th, dth, ddth, tau, F = state(rng, chain.n, (N,))
    per = lambda f, *a: np.stack([f(*(x[k] for x in a)) for k in range(N)])  # noqa: E731
    checks = [
        (lambda *a: rd.inverse_dynamics(chain, *a[:3], F_tip=a[3]), (th, dth, ddth, F)),
        (lambda *a: rd.mass_matrix(chain, *a), (th,)),
        (lambda *a: rd.mass_matrix(chain, *a, method="columns"), (th,)),
        (lambda *a: rd.forward_dynamics(chain, *a), (th, dth, tau)),
        (lambda *a: rd.forward_dynamics(chain, *a, method="solve"), (th, dth, tau)),
        (lambda *a: rd.velocity_quadratic_forces(chain, *a), (th, dth)),
        (lambda *a: rd.gravity_forces(chain, *a), (th,)),
        (lambda *a: rd.end_effector_forces(chain, *a), (th, F)),
        (lambda *a: rd.christoffel_symbols(chain, *a), (th,)),
        (lambda *a: rd.coriolis_matrix(chain, *a), (th, dth)),
        (lambda *a: rd.kinetic_energy(chain, *a), (th, dth)),
        (lambda *a: rd.potential_energy(chain, *a), (th,)),
        (lambda *a: rd.link_frames(chain, *a), (th,)),
        (lambda *a: rd.body_jacobian(chain, *a), (th,)),
        (lambda *a: rd.point_jacobian(chain, *a), (th,)),
        (lambda *a: rd.point_jacobian_dot_dtheta(chain, *a), (th, dth)),
    ]
    for f, args in checks:
        np.testing.assert_allclose(f(*args), per(f, *args), rtol=1e-10, atol=1e-10)


def test_batch_dimensions_broadcast():
    ur5 = rd.robots.ur5()
    th = np.random.default_rng(0).uniform(-1, 1, (4, 3, 6))
    tau = rd.inverse_dynamics(ur5, th, np.zeros(6), np.zeros(6))  # (4, 3, 6) against (6,)
    assert tau.shape == (4, 3, 6)
    np.testing.assert_allclose(tau[2, 1], rd.gravity_forces(ur5, th[2, 1]), atol=1e-10)
    assert rd.mass_matrix(ur5, th).shape == (4, 3, 6, 6)


def test_large_batches_use_the_structure_of_arrays_kernel_with_the_same_answers():
    from robodyn import _soa
    ur5 = rd.robots.ur5()
    N = _soa.SOA_MIN_BATCH + 1
    th, dth, ddth, _, F = state(np.random.default_rng(9), 6, (N,))
    big = rd.inverse_dynamics(ur5, th, dth, ddth, F_tip=F)
    small = np.concatenate([rd.inverse_dynamics(ur5, th[:8], dth[:8], ddth[:8], F_tip=F[:8]),
                            rd.inverse_dynamics(ur5, th[8:], dth[8:], ddth[8:], F_tip=F[8:])])
    np.testing.assert_allclose(big, small, rtol=1e-11, atol=1e-11)
    assert N - 8 < _soa.SOA_MIN_BATCH  # the second call above really used the other kernel
