/*
 * EngineCasing: the instance operations behind the shared FMI layers (common/fmi2_layer.c,
 * common/fmi3_layer.c). instance.c implements common/model_interface.h: a pure function of time
 * (no states, no events, no derivatives), prepared when initialization ends; an FMU state is a
 * pointer-free Snapshot of the parameters and time (state_codec.h).
 */
#ifndef ENGINECASING_INSTANCE_H
#define ENGINECASING_INSTANCE_H

#include "model.h"
#include "model_interface.h"

#endif
