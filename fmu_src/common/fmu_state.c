/* FMU states and their memory, the same for every model: the model says what a snapshot holds
   (state_codec.c: state_capture, state_apply, state_decode, state_encode).

   A state handle comes back from the importer as an opaque pointer, and the importer may hand back
   anything: a state of another instance or another FMU, a freed state, the address of its own handle
   variable. So every state this binary allocates is entered in a registry (handle -> owning instance) and
   setFMUState, freeFMUState, deserializeFMUState (into an existing state) and serializeFMUState accept only a
   handle the registry holds for this instance; anything else is refused with Error and a message, and is
   never dereferenced or freed. The registry is shared by the binary's instances (a spin lock guards it:
   instances may run on different threads) and grows as needed (its own bookkeeping uses malloc). */
#include <stdlib.h>
#include "fmu_instance.h"
#include "token.h"

typedef struct {
    const void *owner;   /* the Model of the instance that allocated the state */
    void *state;
} StateEntry;

static StateEntry *registry;
static size_t n_registered, registry_capacity;

#if defined(__GNUC__) || defined(__clang__)
static volatile char registry_guard;
static void registry_lock(void) { while (__atomic_test_and_set(&registry_guard, __ATOMIC_ACQUIRE)) { } }
static void registry_unlock(void) { __atomic_clear(&registry_guard, __ATOMIC_RELEASE); }
#elif defined(_MSC_VER)
#include <windows.h>
static volatile LONG registry_guard;
static void registry_lock(void) { while (InterlockedExchange(&registry_guard, 1)) { } }
static void registry_unlock(void) { InterlockedExchange(&registry_guard, 0); }
#else
static void registry_lock(void) { }      /* no atomics known: single-threaded importers only */
static void registry_unlock(void) { }
#endif

/* The index of state in the registry, or n_registered when absent (call with the lock held). */
static size_t registry_find(const void *state)
{
    size_t i;
    for (i = 0; i < n_registered; i++)
        if (registry[i].state == state) return i;
    return n_registered;
}

static int registry_add(const void *owner, void *state)
{
    int ok = 1;
    registry_lock();
    if (n_registered == registry_capacity) {
        size_t grown = registry_capacity ? 2 * registry_capacity : 16;
        StateEntry *more = (StateEntry *)realloc(registry, grown * sizeof(StateEntry));
        if (more) {
            registry = more;
            registry_capacity = grown;
        } else {
            ok = 0;
        }
    }
    if (ok) {
        registry[n_registered].owner = owner;
        registry[n_registered].state = state;
        n_registered++;
    }
    registry_unlock();
    return ok;
}

static void registry_remove(const void *state)
{
    size_t i;
    registry_lock();
    i = registry_find(state);
    if (i < n_registered) registry[i] = registry[--n_registered];
    registry_unlock();
}

/* 1 when state was allocated by instance M and not freed since (the pointer is only compared). */
static int state_is_known(const Model *M, const void *state)
{
    size_t i;
    int known;
    registry_lock();
    i = registry_find(state);
    known = i < n_registered && registry[i].owner == (const void *)M;
    registry_unlock();
    return known;
}

/* OK when state is one of M's; else Error with a message naming fn. */
static Status check_known(Model *M, const void *state, const char *fn)
{
    if (!state) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "%s: the state is NULL", fn);
        return STATUS_ERROR;
    }
    if (!state_is_known(M, state)) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "%s: %p is not a state of this instance (never returned by its "
                  "getFMUState or deserializeFMUState, or freed since): refused, left untouched", fn, state);
        return STATUS_ERROR;
    }
    return STATUS_OK;
}

/* *state when it is one of M's (to be overwritten), a new registered snapshot when *state is NULL, else
   NULL with a message. */
static void *new_snapshot(Model *M, void **state, const char *fn)
{
    void *S;
    if (*state) return check_known(M, *state, fn) == STATUS_OK ? *state : NULL;
    S = M->core.alloc(M->core.mem_env, 1, state_snapshot_size());
    if (S && !registry_add(M, S)) {
        M->core.dealloc(M->core.mem_env, S);
        S = NULL;
    }
    if (!S) model_log(M, STATUS_ERROR, LOG_ERROR, "%s: out of memory", fn);
    return S;
}

Status instance_get_state(Model *M, void **state)
{
    void *S;
    if (!state) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "getFMUState: the address for the state is NULL");
        return STATUS_ERROR;
    }
    S = new_snapshot(M, state, "getFMUState");
    if (!S) return STATUS_ERROR;
    state_capture(M, S);
    *state = S;
    return STATUS_OK;
}

Status instance_set_state(Model *M, const void *state)
{
    if (check_known(M, state, "setFMUState") != STATUS_OK) return STATUS_ERROR;
    return state_apply(M, state);
}

Status instance_free_state(Model *M, void **state)
{
    if (!state || !*state) return STATUS_OK;                              /* freeing nothing is allowed */
    if (check_known(M, *state, "freeFMUState") != STATUS_OK) return STATUS_ERROR;   /* never free what we did not allocate */
    registry_remove(*state);
    M->core.dealloc(M->core.mem_env, *state);
    *state = NULL;
    return STATUS_OK;
}

Status instance_deserialize(Model *M, const unsigned char *bytes, size_t size, void **state)
{
    int fresh;
    void *S;
    if (!state || (!bytes && size)) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "deserializeFMUState: NULL %s", state ? "bytes" : "state address");
        return STATUS_ERROR;
    }
    fresh = *state == NULL;
    S = new_snapshot(M, state, "deserializeFMUState");
    if (!S) return STATUS_ERROR;
    if (state_decode(M, INSTANTIATION_TOKEN, bytes, size, S) != STATUS_OK) {
        if (fresh) {
            registry_remove(S);
            M->core.dealloc(M->core.mem_env, S);
        }
        return STATUS_ERROR;
    }
    *state = S;
    return STATUS_OK;
}

Status fmu_serialize(Model *M, const void *state, unsigned char *bytes, size_t size)
{
    if (!state || !bytes || size < state_size()) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "serializeFMUState: NULL state or a buffer of %lu bytes (%lu needed)",
                  (unsigned long)size, (unsigned long)state_size());
        return STATUS_ERROR;
    }
    if (!state_is_known(M, state)) {     /* a handle this instance did not make: never read it */
        model_log(M, STATUS_ERROR, LOG_ERROR, "serializeFMUState: %p is not a state of this instance (never returned "
                  "by its getFMUState or deserializeFMUState, or freed since): refused", (void *)state);
        return STATUS_ERROR;
    }
    state_encode(state, INSTANTIATION_TOKEN, bytes);
    return STATUS_OK;
}
