/* Log categories, message formatting and model_log, shared by every model (see fmu_common.h); the
   one unit every other one logs through, and which calls none of them. */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include "model_interface.h"

static const struct { const char *name; unsigned bit; } CATEGORIES[] = {
    {"logEvents", LOG_EVENTS}, {"logStatusWarning", LOG_WARNING}, {"logStatusDiscard", LOG_DISCARD},
    {"logStatusError", LOG_ERROR}, {"logStatusFatal", LOG_FATAL}, {"logCalls", LOG_CALLS},
    {"logAll", LOG_ALL},
};
#define N_CATEGORIES (sizeof(CATEGORIES) / sizeof(CATEGORIES[0]))

int fmu_log_category(const char *name, unsigned *bit)
{
    size_t i;
    for (i = 0; i < N_CATEGORIES; i++)
        if (name && strcmp(name, CATEGORIES[i].name) == 0) { *bit = CATEGORIES[i].bit; return 1; }
    return 0;
}

void fmu_vlog(LogSink sink, void *env, unsigned mask, Status status, unsigned category,
              const char *fmt, va_list args)
{
    char message[1024];
    const char *name = "logAll";
    size_t i;
    if (!sink || !(mask & category)) return;
    for (i = 0; i < N_CATEGORIES; i++)
        if (CATEGORIES[i].bit == category) { name = CATEGORIES[i].name; break; }
    vsnprintf(message, sizeof(message), fmt, args);
    sink(env, (int)status, name, message);
}

/* model_log (model_interface.h) for every model: the Model's sink and mask, the categories above. */
void model_log(const Model *M, Status status, unsigned category, const char *fmt, ...)
{
    va_list args;
    va_start(args, fmt);
    fmu_vlog(M->core.log_sink, M->core.log_env, M->core.log_mask, status, category, fmt, args);
    va_end(args);
}
