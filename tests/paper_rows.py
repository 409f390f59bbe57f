"""A clamp law's rig-protocol rows against the paper's Tables 3-5 (shared by the law tests).

``rows`` maps (torque N m, level g) to ((f Hz, T) through the FMU, (f, T) of the paper).
"""


def rows_through_fmu(clamp_for) -> dict:
    """The paper's protocol (110-150 Hz up-sweep at 1 Hz/s, g = 9.8 m/s^2) through the FMU for every row of
    Tables 3-5; ``clamp_for(torque)`` gives the FMU parameters of the clamp at that torque (N m)."""
    from classifier.fmu import ClampPipe
    from classifier.fmu.rig_protocol import run_sweep
    from classifier.protocol import Protocol
    from classifier.paper_data import rig_tables

    rows = {}
    with ClampPipe(2) as fmu:
        for _, row in rig_tables().iterrows():
            curve, status, message = run_sweep(fmu, clamp_for(float(row.torque_nm)), float(row.level_g), "up",
                                               Protocol.sweep(tolerance=1e-8))
            assert status == "ok", message
            rows[(row.torque_nm, row.level_g)] = (curve.peak(), (row.frequency_hz, row.transmissibility))
    return rows


def assert_rows_within_tolerance(rows, df_hz: float = 1.0, dT: float = 1.0):
    """Every row within +-df_hz and +-dT of the paper (the brief's calibration targets)."""
    for key, ((f, T), (f_paper, T_paper)) in rows.items():
        assert abs(f - f_paper) <= df_hz, f"{key}: {f:.2f} Hz vs {f_paper} Hz"
        assert abs(T - T_paper) <= dT, f"{key}: T {T:.2f} vs {T_paper}"


def assert_measured_signs_and_order(rows):
    """From 1 g to 2 g the resonance falls and the transmissibility rises, by 1 N m >= 5 N m > 10 N m."""
    rise = {}
    for torque in (1, 5, 10):
        (f1, T1), _ = rows[(torque, 1)]
        (f2, T2), _ = rows[(torque, 2)]
        assert f2 < f1, f"{torque} N m: resonance must fall from 1 g to 2 g"
        assert T2 > T1, f"{torque} N m: transmissibility must rise from 1 g to 2 g"
        rise[torque] = T2 - T1
    assert rise[1] >= rise[5] > rise[10]
