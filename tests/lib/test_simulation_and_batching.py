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


def _rotor():
    """One link turning about a vertical axis (gravity off): joint inertia I = I_c + m r^2, c = 0, g = 0."""
    return rd.robots.planar_nr(1, lengths=0.8, masses=1.5, com=0.5, inertias=0.1, g=0.0)


def test_a_time_dependent_torque_drives_a_rotor_along_its_analytic_motion():
    # I ddtheta = tau(t) = a + b t + c t^2 integrates in closed form; RK4 is exact for a torque quadratic in t
    # (its position update is dt dtheta + dt^2/6 (f(t) + 2 f(t + dt/2)), Simpson's rule for the velocity),
    # so any error in the times handed to tau (a shift by one step, a missing half step) shows at 1e-12.
    rotor = _rotor()
    I = 0.1 + 1.5 * 0.4**2  # parallel-axis theorem about the joint
    np.testing.assert_allclose(rd.mass_matrix(rotor, [0.3]), [[I]], rtol=1e-12)
    a, b, c = 0.2, -0.6, 0.9
    th0, dth0 = 0.3, -0.4
    tr = rd.simulate(rotor, [th0], [dth0], lambda t, q, dq: np.array([a + b * t + c * t * t]), dt=0.01,
                     steps=100)
    t = tr.t
    dth = dth0 + (a * t + b * t**2 / 2 + c * t**3 / 3) / I
    th = th0 + dth0 * t + (a * t**2 / 2 + b * t**3 / 6 + c * t**4 / 12) / I
    np.testing.assert_allclose(tr.dtheta[:, 0], dth, rtol=0, atol=1e-12)
    np.testing.assert_allclose(tr.theta[:, 0], th, rtol=0, atol=1e-12)


@pytest.mark.parametrize("integrator,offsets", [
    ("euler", (0.0,)), ("semi_implicit_euler", (0.0,)), ("rk4", (0.0, 0.5, 0.5, 1.0)),
])
def test_a_callable_torque_sees_time_start_at_zero_and_advance_by_the_step(integrator, offsets):
    # step k starts at t_k = k dt; Euler evaluates tau there, RK4 at t_k, t_k + dt/2 (twice) and t_k + dt
    seen = []

    def tau(t, q, dq):
        seen.append(t)
        return np.zeros(1)

    dt, steps = 0.05, 7
    rd.simulate(_rotor(), [0.0], [1.0], tau, dt=dt, steps=steps, integrator=integrator)
    assert seen[0] == 0.0
    expected = [dt * (k + o) for k in range(steps) for o in offsets]
    np.testing.assert_allclose(seen, expected, rtol=0, atol=1e-15)


def test_simulate_applies_each_robots_own_tip_wrench_and_torque_in_a_batch():
    # a batch of robots, each with its own tip wrench and constant torque, moves like the robots one at a
    # time; the wrenches are large enough to change the motion (so a batch that used one robot's data fails)
    arm = rd.robots.planar_2r()
    rng = np.random.default_rng(11)
    q0 = rng.uniform(-1, 1, (3, 2))
    F = rng.uniform(-3, 3, (3, 6))
    tau = rng.uniform(-2, 2, (3, 2))
    batch = rd.simulate(arm, q0, np.zeros_like(q0), tau, dt=0.01, steps=40, F_tip=F)
    for k in range(3):
        one = rd.simulate(arm, q0[k], [0, 0], tau[k], dt=0.01, steps=40, F_tip=F[k])
        np.testing.assert_allclose(batch.theta[:, k], one.theta, atol=1e-13)
        free = rd.simulate(arm, q0[k], [0, 0], tau[k], dt=0.01, steps=40)
        assert np.abs(one.theta[-1] - free.theta[-1]).max() > 1e-2


def test_simulation_with_a_tip_wrench_follows_forward_dynamics_with_that_wrench():
    # an independent integration: RK4 written out here on rd.forward_dynamics with the same constant F_tip
    ur5 = rd.robots.ur5()
    rng = np.random.default_rng(12)
    th, dth = rng.uniform(-1, 1, (2, 6))
    F = np.array([0.5, -0.3, 0.2, 4.0, -6.0, 5.0])
    dt, steps = 0.01, 30
    tr = rd.simulate(ur5, th, dth, np.zeros(6), dt=dt, steps=steps, F_tip=F)

    def f(q, dq):
        return rd.forward_dynamics(ur5, q, dq, np.zeros(6), F_tip=F)

    for k in range(steps):
        k1v, k1a = dth, f(th, dth)
        k2v, k2a = dth + dt / 2 * k1a, f(th + dt / 2 * k1v, dth + dt / 2 * k1a)
        k3v, k3a = dth + dt / 2 * k2a, f(th + dt / 2 * k2v, dth + dt / 2 * k2a)
        k4v, k4a = dth + dt * k3a, f(th + dt * k3v, dth + dt * k3a)
        th = th + dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
        dth = dth + dt / 6 * (k1a + 2 * k2a + 2 * k3a + k4a)
        np.testing.assert_allclose(tr.theta[k + 1], th, rtol=1e-11, atol=1e-11)
        np.testing.assert_allclose(tr.dtheta[k + 1], dth, rtol=1e-11, atol=1e-11)


def test_reported_energy_is_kinetic_plus_potential_for_the_gravity_simulated():
    # With g = 0 there is no potential: the energy is the kinetic energy, conserved by the free motion.
    # With another g (sideways and stronger than the chain's), it is K + P for that g, and conserved too.
    ur5 = rd.robots.ur5()
    rng = np.random.default_rng(13)
    th0, dth0 = rng.uniform(-1, 1, (2, 6))
    for g in (np.zeros(3), np.array([3.0, -4.0, -12.0])):
        tr = rd.simulate(ur5, th0, dth0, np.zeros(6), dt=0.005, steps=200, g=g)
        K = rd.kinetic_energy(ur5, tr.theta, tr.dtheta)
        P = rd.potential_energy(ur5, tr.theta, g=g)
        np.testing.assert_allclose(tr.energy, K + P, rtol=1e-12, atol=1e-12)
        assert np.ptp(tr.energy) < 1e-6 * np.abs(tr.energy).max()
        assert np.ptp(K) > 1e-3 or not g.any()  # with gravity, energy really moved between K and P
    # the chain's own gravity gives another potential at the same states: P depends on g
    assert abs(rd.potential_energy(ur5, th0) - rd.potential_energy(ur5, th0, g=np.zeros(3))) > 1e-2


def test_a_spring_feedback_torque_makes_the_rotor_oscillate_harmonically():
    # tau = -k theta on I ddtheta = tau: theta(t) = theta0 cos(w t) + dtheta0 / w sin(w t), w = sqrt(k / I).
    # The torque depends on the state, so RK4 must evaluate it at each stage's state to keep its fourth-order
    # accuracy: here its error is about 2e-8, while a torque taken at the step's start errs by about 2e-2.
    rotor = _rotor()
    I, k = 0.1 + 1.5 * 0.4**2, 2.0
    w = np.sqrt(k / I)
    th0, dth0 = 0.5, -0.2
    tr = rd.simulate(rotor, [th0], [dth0], lambda t, q, dq: -k * q, dt=0.01, steps=300)
    c, s = np.cos(w * tr.t), np.sin(w * tr.t)
    np.testing.assert_allclose(tr.theta[:, 0], th0 * c + dth0 / w * s, atol=1e-6)
    np.testing.assert_allclose(tr.dtheta[:, 0], -th0 * w * s + dth0 * c, atol=1e-6)
