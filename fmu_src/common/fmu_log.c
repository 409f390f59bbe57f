/* Log categories and message formatting, shared by every model (see fmu_common.h). */
#include <stdio.h>
#include <string.h>
#include "fmu_common.h"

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
