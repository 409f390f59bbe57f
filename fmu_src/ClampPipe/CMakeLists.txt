# ClampPipe FMU: the clamp-pipe model, built from ../CMakeLists.txt with add_subdirectory (which
# gives add_fmu, FMI_HEADERS_DIR, CLAMP_FMU_OUT and CLAMP_VERSION). Packs ClampPipe-fmi2.fmu and
# ClampPipe-fmi3.fmu (Model Exchange + Co-Simulation, binary and sources) into CLAMP_FMU_OUT.
if(NOT COMMAND add_fmu)
  message(FATAL_ERROR "configure fmu_src/ (the top CMakeLists.txt), not fmu_src/ClampPipe/")
endif()

# used by the modelDescription templates
set(LAW_NOTE "calibrated to the paper's Tables 3-5 over 0.5-12 N m: softening cubic, viscous damping and regularised Coulomb friction from the torque; see docs/clamp-law.md")

# compiled-in defaults other than config.h's, NAME=VALUE for DEFAULT_NAME (a calibrated FMU:
# classifier/fmu/defaults_build.py passes -DCLAMP_DEFAULTS="K=1.2e5;SPRING=SPRING_CUBIC")
set(CLAMP_DEFAULTS "" CACHE STRING "ClampPipe build-time defaults, NAME=VALUE;... (DEFAULT_NAME of config.h)")

add_fmu(MODEL ClampPipe
  SOURCES model.c integrator.c instance.c state_codec.c
  HEADERS config.h model.h integrator.h dop853_tableau.h instance.h state_codec.h
  DEFAULTS ${CLAMP_DEFAULTS})
