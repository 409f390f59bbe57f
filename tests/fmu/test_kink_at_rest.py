"""A pipe at rest exactly on a clearance kink (x = +-gap/2, v = 0) goes where the force pushes it.

On the kink the spring force is zero on both pieces, so the velocity cannot choose the piece: the
acceleration does. Pushed into the contact, the motion is the contact spring's step response; pushed
back into the gap, it is free flight against the viscous damping. Both against closed forms, through
Model Exchange (fmpy's CVode: the piece chosen at initialization is the one it integrates, as an
event indicator that starts at zero reports no crossing) and Co-Simulation, FMI 2 and FMI 3.

Before this was fixed, the piece at rest was always the gap's (v > 0 decided alone): in Model Exchange
a pipe pushed into the contact flew through the spring (x - gap/2 = 5.9e-6 m after 2 ms instead of
4.7e-6 m).
"""
import numpy as np
import pytest
from fmpy import simulate_fmu

M, K, C, GAP = 0.162, 1.129e5, 9.996, 7.6e-5
D = GAP / 2
T = np.linspace(0.0, 2e-3, 21)


def free_flight(force, t):
    """m x'' + c x' = F from rest: the displacement from the start (m)."""
    tau = M / C
    return force / C * (t - tau * (1.0 - np.exp(-t / tau)))


def contact_step(force, t):
    """m y'' + c y' + k y = F from rest (y = x -+ gap/2): the underdamped step response (m)."""
    wn = np.sqrt(K / M)
    zeta = C / (2.0 * np.sqrt(K * M))
    wd = wn * np.sqrt(1.0 - zeta ** 2)
    decay = np.exp(-zeta * wn * t)
    return force / K * (1.0 - decay * (np.cos(wd * t) + zeta / np.sqrt(1.0 - zeta ** 2) * np.sin(wd * t)))


#: (kink x0, force N, closed form): into the contact and back into the gap, at either kink
CASES = {
    "upper kink, pushed into contact": (D, 0.5, contact_step),
    "upper kink, pushed into the gap": (D, -0.5, free_flight),
    "lower kink, pushed into contact": (-D, -0.5, contact_step),
    "lower kink, pushed into the gap": (-D, 0.5, free_flight),
}


@pytest.mark.parametrize("interface", ["ModelExchange", "CoSimulation"])
@pytest.mark.parametrize("case", list(CASES))
def test_at_rest_on_a_kink_the_force_chooses_the_piece(any_fmu, interface, case):
    _, path = any_fmu
    x0, force, closed_form = CASES[case]
    start = dict(spring=2, excitation=1, m=M, k=K, c=C, gap=GAP, F_in=force, x=x0, v=0.0)
    r = simulate_fmu(path, fmi_type=interface, start_values=start, stop_time=T[-1], output_interval=1e-4,
                     output=["x"], relative_tolerance=1e-8)
    moved = np.interp(T, r["time"], r["x"]) - x0
    expected = closed_form(force, T)
    err = np.max(np.abs(moved - expected)) / np.max(np.abs(expected))
    assert err < 1e-3, f"{case} ({interface}): x - x0 = {moved[-1]:.4e} m at 2 ms, closed form {expected[-1]:.4e} m"


def test_the_two_closed_forms_differ_by_far_more_than_the_tolerance():
    """The cases can tell the pieces apart: after 2 ms the spring has taken a fifth of the free motion."""
    assert abs(free_flight(0.5, T[-1]) - contact_step(0.5, T[-1])) > 0.1 * abs(free_flight(0.5, T[-1]))
