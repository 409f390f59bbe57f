/*
 * Binaries that load on glibc 2.17 and later: the libm functions whose default symbol version is
 * newer than the platform's first (exp, log, pow: GLIBC_2.29; hypot: GLIBC_2.35) are bound to
 * that first version, which every glibc keeps. Only where FMU_GLIBC_COMPAT is defined (the CMake
 * build, which links libm): a source build without it (fmpy's, which may not link libm) gets the
 * default versions of the build machine. Other C libraries and platforms: nothing changes.
 * tests/importer/test_binaries.py checks the versions the built binaries require.
 */
#ifndef FMU_GLIBC_COMPAT_H
#define FMU_GLIBC_COMPAT_H

#if defined(__linux__) && (defined(__x86_64__) || defined(__aarch64__))
#include <stddef.h>   /* any C library header defines __GLIBC__ under glibc */
#if defined(__GLIBC__) && defined(FMU_GLIBC_COMPAT)
#if defined(__x86_64__)
#define FMU_GLIBC_BASE "GLIBC_2.2.5"
#else
#define FMU_GLIBC_BASE "GLIBC_2.17"
#endif
__asm__(".symver exp,exp@" FMU_GLIBC_BASE);
__asm__(".symver log,log@" FMU_GLIBC_BASE);
__asm__(".symver pow,pow@" FMU_GLIBC_BASE);
__asm__(".symver hypot,hypot@" FMU_GLIBC_BASE);
#endif
#endif

#endif
