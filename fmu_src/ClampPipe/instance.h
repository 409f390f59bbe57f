/*
 * ClampPipe: the instance operations behind the shared FMI layers (common/fmi2_layer.c,
 * common/fmi3_layer.c). instance.c implements common/model_interface.h: the Co-Simulation step
 * runs the DOP853 integrator, the events are the drive-period boundaries and the clearance kinks,
 * and an FMU state is a copy of the whole Model (serialized by state_codec.c).
 */
#ifndef CLAMPPIPE_INSTANCE_H
#define CLAMPPIPE_INSTANCE_H

#include "model.h"
#include "model_interface.h"

#endif
