/*
 * What every model and the shared FMI layers have in common, independent of the model and of
 * the FMI version: status codes, the life-cycle phases, the log categories and the log and
 * memory hooks the FMI layer hands to a model. Each model's model.h includes this header.
 */
#ifndef FMU_COMMON_H
#define FMU_COMMON_H

#include <stdarg.h>
#include <stddef.h>
#include "glibc_compat.h"   /* loadable on glibc 2.17 and later */

/* The values are those of fmi2Status and fmi3Status (OK, Warning, Discard, Error). */
typedef enum { STATUS_OK = 0, STATUS_WARNING = 1, STATUS_DISCARD = 2, STATUS_ERROR = 3 } Status;

/* Log categories (bit flags); their names (fmu_log.c) are the modelDescription's LogCategories. */
typedef enum {
    LOG_EVENTS = 1, LOG_WARNING = 2, LOG_DISCARD = 4, LOG_ERROR = 8, LOG_FATAL = 16, LOG_CALLS = 32
} LogCategory;
#define LOG_ALL (LOG_EVENTS | LOG_WARNING | LOG_DISCARD | LOG_ERROR | LOG_FATAL | LOG_CALLS)

/* Where the instance is in the FMI life cycle (both versions map onto this). */
typedef enum {
    PHASE_INSTANTIATED, PHASE_INITIALIZATION, PHASE_STEP, PHASE_EVENT, PHASE_CONTINUOUS,
    PHASE_TERMINATED, PHASE_ERROR
} LifePhase;

/* Hooks supplied by the FMI layer: a message sink and calloc/free-like memory functions. */
typedef void (*LogSink)(void *env, int status, const char *category, const char *message);
typedef void *(*AllocFn)(void *env, size_t n, size_t size);
typedef void (*FreeFn)(void *env, void *p);

/* What the shared code (FMI layers, fmu_life_cycle.c, fmu_instance.c, fmu_log.c) reads and writes of every model's
   instance: each model's struct Model has it as its member core, so the compiler checks every use. */
typedef struct {
    LifePhase phase;
    double time, start_time;     /* s */
    unsigned log_mask;           /* LOG_* bits enabled */
    LogSink log_sink;
    void *log_env;
    const char *instance_name;
    AllocFn alloc;               /* memory for FMU states and the model's own (calloc-like) */
    FreeFn dealloc;
    void *mem_env;
} FmuCore;

/* Copy into core what the host gave the instance (logging, name, memory functions): what a reset or a
   restored state keeps of the instance it happens in. */
static inline void fmu_core_keep_host(FmuCore *core, const FmuCore *host)
{
    core->log_mask = host->log_mask;
    core->log_sink = host->log_sink;
    core->log_env = host->log_env;
    core->instance_name = host->instance_name;
    core->alloc = host->alloc;
    core->dealloc = host->dealloc;
    core->mem_env = host->mem_env;
}


/* The category bit of a category name ("logEvents", ..., "logAll"); 0 for an unknown name. */
int fmu_log_category(const char *name, unsigned *bit);

/* Format a message and hand it to sink with its category's name, if the category is in mask
   (a model's model_log is this, on its own log members). */
void fmu_vlog(LogSink sink, void *env, unsigned mask, Status status, unsigned category,
              const char *fmt, va_list args);

#endif
