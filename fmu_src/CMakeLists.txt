# ClampPipe FMU: builds the FMI 2.0 and FMI 3.0 binaries from one model source and packs
# each into an FMU (Model Exchange + Co-Simulation, binary and sources). The EngineCasing
# excitation FMU (EngineCasing/) is built and packed into CLAMP_FMU_OUT alongside. Both models
# share the FMI layers, the instance and state-frame code and the packing in common/ (add_fmu).
#
#   cmake -S fmu_src -B build/fmu -DFMI_HEADERS_DIR=<fmpy>/c-code -DCLAMP_FMU_OUT=build/fmus
#   cmake --build build/fmu
#
# FMI headers come from a dependency (fmpy ships them); they are not part of this repository.
cmake_minimum_required(VERSION 3.16)
project(ClampPipe C)

set(CLAMP_VERSION "0.1.0" CACHE STRING "Version written into the model descriptions")
set(CLAMP_FMU_OUT "${CMAKE_BINARY_DIR}/fmus" CACHE PATH "Where the .fmu files go")
set(FMI_HEADERS_DIR "" CACHE PATH "Folder with fmi2Functions.h and fmi3Functions.h")

if(NOT FMI_HEADERS_DIR)
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  execute_process(
    COMMAND ${Python3_EXECUTABLE} -c "import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), 'c-code'))"
    OUTPUT_VARIABLE FMI_HEADERS_DIR OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE found)
  if(NOT found EQUAL 0)
    message(FATAL_ERROR "FMI headers not found: install fmpy or pass -DFMI_HEADERS_DIR=...")
  endif()
endif()
if(NOT EXISTS "${FMI_HEADERS_DIR}/fmi3Functions.h")
  message(FATAL_ERROR "FMI_HEADERS_DIR=${FMI_HEADERS_DIR} has no fmi3Functions.h")
endif()

include(common/pack_fmu.cmake)   # add_fmu: the shared FMI layers, the token and the packing

# used by the modelDescription templates
set(LAW_NOTE "calibrated to the paper's Tables 3-5 over 0.5-12 N m: softening cubic, viscous damping and regularised Coulomb friction from the torque; see docs/clamp-law.md")

add_fmu(MODEL ClampPipe
  SOURCES model.c integrator.c instance.c state_codec.c
  HEADERS config.h model.h integrator.h dop853_tableau.h instance.h state_codec.h)

# The engine-casing vibration source that drives ClampPipe's a_base_in in co-simulations.
add_subdirectory(EngineCasing)
