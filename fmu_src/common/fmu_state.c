/* FMU states, reset and the memory of both, the same for every model: the model says what a
   snapshot holds (state_codec.c: state_capture, state_apply, state_decode, state_encode). */
#include "fmu_instance.h"
#include "token.h"

static void *new_snapshot(Model *M, void **state, const char *fn)
{
    void *S = *state ? *state : M->core.alloc(M->core.mem_env, 1, state_snapshot_size());
    if (!S) model_log(M, STATUS_ERROR, LOG_ERROR, "%s: out of memory", fn);
    return S;
}

Status instance_get_state(Model *M, void **state)
{
    void *S = new_snapshot(M, state, "getFMUState");
    if (!S) return STATUS_ERROR;
    state_capture(M, S);
    *state = S;
    return STATUS_OK;
}

Status instance_set_state(Model *M, const void *state)
{
    if (!state) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "setFMUState: the state is NULL");
        return STATUS_ERROR;
    }
    return state_apply(M, state);
}

void instance_free_state(Model *M, void **state)
{
    if (state && *state) M->core.dealloc(M->core.mem_env, *state);
    if (state) *state = NULL;
}

Status instance_deserialize(Model *M, const unsigned char *bytes, size_t size, void **state)
{
    int fresh = *state == NULL;
    void *S = new_snapshot(M, state, "deserializeFMUState");
    if (!S) return STATUS_ERROR;
    if (state_decode(M, INSTANTIATION_TOKEN, bytes, size, S) != STATUS_OK) {
        if (fresh) M->core.dealloc(M->core.mem_env, S);
        return STATUS_ERROR;
    }
    *state = S;
    return STATUS_OK;
}

void instance_reset(Model *M)
{
    FmuCore keep = M->core;
    model_reset(M);
    fmu_core_keep_host(&M->core, &keep);
    M->core.phase = PHASE_INSTANTIATED;
}
