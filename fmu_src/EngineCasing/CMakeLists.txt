# EngineCasing FMU: the engine-casing vibration source, built from ../CMakeLists.txt with
# add_subdirectory (which gives add_fmu, FMI_HEADERS_DIR, CLAMP_FMU_OUT and CLAMP_VERSION).
# Packs EngineCasing-fmi2.fmu and EngineCasing-fmi3.fmu (Model Exchange + Co-Simulation,
# binary and sources) into CLAMP_FMU_OUT.
if(NOT COMMAND add_fmu)
  message(FATAL_ERROR "configure fmu_src/ (the top CMakeLists.txt), not fmu_src/EngineCasing/")
endif()

add_fmu(MODEL EngineCasing
  SOURCES model.c instance.c state_codec.c
  HEADERS config.h model.h instance.h state_codec.h)
