/*
 * ClampPipe: configuration of the clamp-pipe model.
 *
 * Everything that names or sizes the model lives here: the model identifier, the value
 * references (they must match the modelDescription templates), the number of states and
 * event indicators, and the default (start) values, which are the paper's 5 N m case
 * (Lin et al., IEEE Access 9, 2021, Table 2 and Eq. 30).
 */
#ifndef CLAMPPIPE_CONFIG_H
#define CLAMPPIPE_CONFIG_H

#define MODEL_IDENTIFIER ClampPipe
#define MODEL_IDENTIFIER_STRING "ClampPipe"

/* Continuous states: x, v and six drive-period quadratures (see model.h). */
#define N_STATES 8
/* Event indicators: the two kinks of the clearance spring (x = +gap/2, x = -gap/2) and the top
   of the softening well (|x| = x_escape). */
#define N_EVENT_INDICATORS 3

/* Nominal sizes of the states (x, v, the quadratures of x, a_abs, F_support), as in the templates. */
#define STATE_NOMINALS {1e-4, 0.1, 3e-4, 3e-4, 300.0, 300.0, 30.0, 30.0}

/* The model has Boolean variables (model_get_bool, model_set_bool). */
#define HAS_BOOLEANS 1

/* Capabilities, for the shared FMI layers (common/model_interface.h); as in the templates. */
#define PROVIDES_DIRECTIONAL_DERIVATIVE 1
#define PROVIDES_ADJOINT_DERIVATIVE 1
#define FMI2_USES_MEMORY_CALLBACKS 0   /* canNotUseMemoryManagementFunctions = "true" */
#define FMI3_INTEGER_BITS 64           /* the enumerations spring and excitation are Int64 in FMI 3 */

/* Value references. Keep in step with modelDescription_fmi2.xml.in / _fmi3.xml.in. */
typedef enum {
    VR_TIME = 0,
    /* parameters */
    VR_M = 1, VR_K = 2, VR_C = 3, VR_B = 4, VR_GAP = 5, VR_TORQUE = 6,
    VR_SPRING = 7, VR_EXCITATION = 8,
    VR_F0 = 9, VR_F_EXC = 10, VR_AMP_G = 11, VR_F_START = 12, VR_F_STOP = 13,
    VR_SWEEP_RATE = 14, VR_G_N = 15, VR_F_C = 16, VR_V_EPS = 17,
    /* inputs */
    VR_F_IN = 20, VR_A_BASE_IN = 21,
    /* outputs */
    VR_X = 30, VR_V = 31, VR_A_ABS = 32, VR_F_SUPPORT = 33, VR_F_DRIVE = 34,
    VR_A_BASE = 35, VR_X_AMP = 36, VR_A_ABS_AMP = 37, VR_F_SUPPORT_AMP = 38,
    VR_TRANSMISSIBILITY = 39, VR_PHASE = 40,
    VR_ESCAPED = 41,                      /* Boolean */
    /* derivatives and the period quadrature states */
    VR_DER_X = 50, VR_DER_V = 51,
    VR_Q_X_C = 52, VR_Q_X_S = 53, VR_Q_A_C = 54, VR_Q_A_S = 55, VR_Q_F_C = 56, VR_Q_F_S = 57,
    VR_DER_Q_X_C = 58, VR_DER_Q_X_S = 59, VR_DER_Q_A_C = 60, VR_DER_Q_A_S = 61,
    VR_DER_Q_F_C = 62, VR_DER_Q_F_S = 63,
    /* calculated parameters: the clamp as the model uses it */
    VR_K_EFF = 70, VR_C_EFF = 71, VR_B_EFF = 72, VR_F_C_EFF = 73, VR_GAP_EFF = 74,
    VR_F_N = 75, VR_X_ESCAPE = 76, VR_V_EPS_EFF = 77,
    /* event indicators */
    VR_Z_UPPER = 80, VR_Z_LOWER = 81, VR_Z_ESCAPE = 82
} ValueReference;

#define VR_MAX 82

/* Enumerations */
typedef enum { SPRING_CUBIC = 1, SPRING_CLEARANCE = 2, SPRING_CLAMP_LAW = 3 } SpringKind;
typedef enum {
    EXCITATION_FORCE_INPUT = 1,
    EXCITATION_BASE_INPUT = 2,
    EXCITATION_HARMONIC_FORCE = 3,
    EXCITATION_BASE_SWEEP = 4
} ExcitationKind;

/* Default values: Table 2 / Eq. 30 of the paper (5 N m clamp, linear identification). */
#define DEFAULT_M          0.162       /* kg, pipe mass */
#define DEFAULT_K          1.129e5     /* N/m, support stiffness */
#define DEFAULT_C          9.996       /* N s/m, viscous damping */
#define DEFAULT_B          0.0         /* N/m^3, cubic coefficient (Eq. 30 is linear) */
#define DEFAULT_GAP        7.6e-5      /* m, full clearance s at 5 N m (Fig. 8) */
#define DEFAULT_TORQUE     5.0         /* N m */
#define DEFAULT_SPRING     SPRING_CUBIC
#define DEFAULT_EXCITATION EXCITATION_HARMONIC_FORCE
#define DEFAULT_F0         6.378       /* N, Table 2 */
#define DEFAULT_F_EXC      136.0       /* Hz, 854.513 rad/s */
#define DEFAULT_AMP_G      2.0         /* g, the level of Table 2's test */
#define DEFAULT_F_START    110.0       /* Hz, rig sweep */
#define DEFAULT_F_STOP     150.0       /* Hz */
#define DEFAULT_SWEEP_RATE 1.0         /* Hz/s */
#define DEFAULT_G_N        9.80665     /* m/s^2, standard gravity (the paper used 9.8) */
#define DEFAULT_F_C        0.0         /* N, Coulomb friction force of the cubic/clearance springs */
#define DEFAULT_V_EPS      1.0e-3      /* m/s, regularisation velocity of the friction */

/* The calibrated clamp law (spring = 3); constants fitted in classifier/physics/clamp_law_fit.py,
   documented one by one in classifier/physics/clamp_law.py and docs/clamp-law.md. */
#define LAW_K_NUT        0.20          /* -      nut factor of T = K D P (literature) */
#define LAW_D_BOLT       5.0e-3        /* m      clamp bolt diameter (M5, assumed) */
#define LAW_P_SEAT       1.0e4         /* N      preload at which half the liner is seated (fitted) */
#define LAW_N_SEAT       4.0           /* -      exponent of the seating curve (chosen) */
#define LAW_K_TIGHT      1.2074e5      /* N/m    support stiffness, fully seated (fitted) */
#define LAW_K_LOOSE_DROP 2.6281e-2     /* -      stiffness fraction lost fully unseated (fitted) */
#define LAW_C_TIGHT      5.5257        /* N s/m  viscous damping, fully seated (fitted) */
#define LAW_C_LOOSE_DROP 0.15582       /* -      viscous damping fraction lost fully unseated (fitted) */
#define LAW_B_TIGHT      -5.5345e9     /* N/m^3  residual softening, seated (fitted) */
#define LAW_B_LOOSE      -6.8069e9     /* N/m^3  extra softening, fully unseated (fitted) */
#define LAW_MU_LINER     0.20          /* -      friction coefficient pipe/liner (literature) */
#define LAW_N_LOOSE      0.73885       /* N      residual contact load on the unseated liner (fitted) */
#define LAW_V_EPS        0.05          /* m/s    friction regularisation velocity (chosen; see docs) */
#define LAW_S_LOOSE      1.7226666666666667e-4  /* m      clearance fully unseated: s(5) - s(10) = 7.6e-5 m (derived) */

/* Co-Simulation integrator: relative tolerance when the importer gives none. */
#define DEFAULT_REL_TOL 1.0e-9

#endif
