# The project's FMUs, each built as FMI 2.0 and FMI 3.0 (Model Exchange + Co-Simulation, binary
# and sources) into CLAMP_FMU_OUT:
#   ClampPipe/     the clamp-pipe model (the product)
#   EngineCasing/  the engine-casing vibration source that drives ClampPipe's a_base_in in
#                  co-simulations
# Both share the FMI layers, the life cycle, the FMU states (frame and field table), the logging and
# the packing in common/ (add_fmu).
#
#   cmake -S fmu_src -B build/fmu -DFMI_HEADERS_DIR=<fmpy>/c-code -DCLAMP_FMU_OUT=build/fmus
#   cmake --build build/fmu
#
# FMI headers come from a dependency (fmpy ships them); they are not part of this repository.
cmake_minimum_required(VERSION 3.16)
project(ClampPipeFMUs C)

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

add_subdirectory(ClampPipe)
add_subdirectory(EngineCasing)
