"""The paper's formulas, analytic frequency responses and the clamp laws (imports only the package's base).

Modules
-------
rayleigh          Eq. 1-2, Rayleigh damping
clearance         Eq. 4/31 clearance spring, Eq. 32 cubic fit, dead-zone describing function
clamp             the clamp-parameter type (ClampParameters, ClampAtTorque) and its modal conversions
table2            Table 2 linear identification, Eq. 30/33/34 coefficients
multiple_scales   Eq. 28/29/35 primary resonance by multiple scales
harmonic_balance  single-harmonic balance (HB1), linear receptance and transmissibility
describing        describing functions of the tanh friction and the cubic spring
hb1_friction      HB1 of the clamp with cubic spring and tanh friction, base excited, branch following
validity          eps = |b/m| a^2 / w_n^2, WeakNonlinearityWarning, softening-well escape
clamp_law(_alt)   the calibrated clamp laws (calibration: classifier/calibration/)
torque_posterior  posterior over torque given identified parameters

The paper's reproduction is classifier/paper/.
"""
from .clearance import CubicFit, EQ31_GAP, EQ31_K, clearance_force, cubic_fit, describing_stiffness, fit_range_for
from .harmonic_balance import (
    FrequencyResponse,
    hb1_amplitude,
    hb1_backbone,
    hb1_base_response,
    hb1_fold_frequencies,
    hb1_force_response,
    hb1_frequencies_of_amplitude,
    hb1_is_stable,
    hb1_phase,
    hb1_transmissibility,
    linear_receptance,
    linear_transmissibility,
)
from .table2 import (
    G_PAPER,
    PAPER_EQ32,
    PAPER_EQ34,
    PAPER_TABLE2,
    equation_coefficients,
    identify_linear,
    mass_implied_by_table2,
)
from .multiple_scales import (
    ms_amplitude,
    ms_backbone,
    ms_detuning,
    ms_fold_frequencies,
    ms_hysteresis_onset,
    ms_is_stable,
    ms_kappa,
    ms_phase,
)
from .rayleigh import rayleigh_coefficients, rayleigh_damping, rayleigh_damping_ratio
from .validity import (
    WeakNonlinearityWarning,
    nonlinearity_eps,
    simulate_until_escape,
    softening_well,
)
