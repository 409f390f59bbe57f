/*
 * EngineCasing: configuration of the engine-casing vibration source.
 *
 * Everything that names or sizes the model lives here: the model identifier, the value
 * references (they must match the modelDescription templates), the default (start) values
 * and the ranges the setters enforce (the same numbers as the min/max of the templates).
 */
#ifndef ENGINECASING_CONFIG_H
#define ENGINECASING_CONFIG_H

#define MODEL_IDENTIFIER EngineCasing
#define MODEL_IDENTIFIER_STRING "EngineCasing"

/* A pure function of time: no continuous states, no event indicators. */
#define N_STATES 0
#define N_EVENT_INDICATORS 0

/* Capabilities, for the shared FMI layers (common/model_interface.h); as in the templates.
   No derivatives: the model has no inputs or continuous states. */
#define PROVIDES_DIRECTIONAL_DERIVATIVE 0
#define PROVIDES_ADJOINT_DERIVATIVE 0
#define FMI2_USES_MEMORY_CALLBACKS 1   /* the multisine table and the FMU states */
#define FMI3_INTEGER_BITS 32           /* noise_components and seed are Int32 in FMI 3 */

/* Value references. Keep in step with modelDescription_fmi2.xml.in / _fmi3.xml.in. */
typedef enum {
    VR_TIME = 0,
    /* Float64 parameters (fixed) */
    VR_F_SHAFT_START = 1, VR_F_SHAFT_STOP = 2, VR_RUN_UP_RATE = 3, VR_RUN_UP_START = 4,
    VR_AMP_1X = 5, VR_AMP_2X = 6, VR_F_REF = 7, VR_AMPLITUDE_EXPONENT = 8, VR_PHASE_2X = 9,
    VR_NOISE_RMS = 10, VR_NOISE_F_LOW = 11, VR_NOISE_F_HIGH = 12,
    /* integer parameters (fixed) */
    VR_NOISE_COMPONENTS = 13, VR_SEED = 14,
    /* outputs */
    VR_A_CASING = 20, VR_A_1X = 21, VR_A_2X = 22, VR_A_NOISE = 23, VR_F_SHAFT = 24, VR_THETA_SHAFT = 25
} ValueReference;

#define VR_MAX 25

/* Default values: a run-up from 50 to 150 Hz at 10 Hz/s, starting at 0.2 s. */
#define DEFAULT_F_SHAFT_START      50.0        /* Hz    shaft frequency before and at the start of the run-up */
#define DEFAULT_F_SHAFT_STOP       150.0       /* Hz    shaft frequency after the run-up (< start: run-down) */
#define DEFAULT_RUN_UP_RATE        10.0        /* Hz/s  magnitude of the frequency ramp */
#define DEFAULT_RUN_UP_START       0.2         /* s     the ramp starts here */
#define DEFAULT_AMP_1X             9.80665     /* m/s2  1x order amplitude at f_ref (1 g) */
#define DEFAULT_AMP_2X             4.903325    /* m/s2  2x order amplitude at f_ref (0.5 g) */
#define DEFAULT_F_REF              135.0       /* Hz    reference shaft frequency of the amplitudes */
#define DEFAULT_AMPLITUDE_EXPONENT 2.0         /* -     amplitude ~ (f / f_ref)^exponent (unbalance: 2) */
#define DEFAULT_PHASE_2X           0.0         /* rad   phase of the 2x order */
#define DEFAULT_NOISE_RMS          0.5         /* m/s2  RMS of the broadband multisine */
#define DEFAULT_NOISE_F_LOW        20.0        /* Hz    lower band edge of the noise */
#define DEFAULT_NOISE_F_HIGH       2000.0      /* Hz    upper band edge of the noise */
#define DEFAULT_NOISE_COMPONENTS   64          /* -     number of multisine components */
#define DEFAULT_SEED               1           /* -     splitmix64 seed of the multisine */

/* Ranges (inclusive), as in the templates. */
#define MAX_NOISE_COMPONENTS 4096
#define MAX_SEED 2147483647

#endif
