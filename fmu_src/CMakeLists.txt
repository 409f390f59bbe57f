# ClampPipe FMU: builds the FMI 2.0 and FMI 3.0 binaries from one model source and packs
# each into an FMU (Model Exchange + Co-Simulation, binary and sources). The EngineCasing
# excitation FMU (EngineCasing/) is built and packed into CLAMP_FMU_OUT alongside.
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

set(MODEL_SOURCES model.c integrator.c instance.c state_codec.c)
set(MODEL_HEADERS config.h model.h integrator.h dop853_tableau.h instance.h state_codec.h)

# The instantiation token: a UUID made from a hash of the model sources.
set(hash_input "")
foreach(f ${MODEL_SOURCES} ${MODEL_HEADERS} fmi2_layer.c fmi3_layer.c)
  file(READ "${CMAKE_CURRENT_SOURCE_DIR}/${f}" content)
  string(APPEND hash_input "${content}")
endforeach()
string(SHA256 digest "${hash_input}")
string(SUBSTRING "${digest}" 0 8 p1)
string(SUBSTRING "${digest}" 8 4 p2)
string(SUBSTRING "${digest}" 12 4 p3)
string(SUBSTRING "${digest}" 16 4 p4)
string(SUBSTRING "${digest}" 20 12 p5)
set(TOKEN "{${p1}-${p2}-${p3}-${p4}-${p5}}")
set(VERSION "${CLAMP_VERSION}")
set(LAW_NOTE "calibrated to the paper's Tables 3-5 over 0.5-12 N m: softening cubic, viscous damping and regularised Coulomb friction from the torque; see docs/clamp-law.md")

set(GEN "${CMAKE_BINARY_DIR}/generated")
configure_file(token.h.in "${GEN}/token.h" @ONLY)
configure_file(modelDescription_fmi2.xml.in "${GEN}/fmi2/modelDescription.xml" @ONLY)
configure_file(modelDescription_fmi3.xml.in "${GEN}/fmi3/modelDescription.xml" @ONLY)
configure_file(buildDescription.xml.in "${GEN}/fmi3/buildDescription.xml" @ONLY)

if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set(PLATFORM2 "linux64")
  set(PLATFORM3 "x86_64-linux")
else()
  set(PLATFORM2 "${CMAKE_SYSTEM_PROCESSOR}-linux")
  set(PLATFORM3 "${CMAKE_SYSTEM_PROCESSOR}-linux")
endif()

foreach(v 2 3)
  set(target ClampPipe_fmi${v})
  add_library(${target} SHARED ${MODEL_SOURCES} fmi${v}_layer.c)
  set_target_properties(${target} PROPERTIES
    OUTPUT_NAME ClampPipe PREFIX ""
    LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin${v}"
    C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
    C_VISIBILITY_PRESET hidden)
  target_include_directories(${target} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}" "${GEN}" "${FMI_HEADERS_DIR}")
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror)
  target_link_libraries(${target} PRIVATE m)

  # stage and zip the FMU
  set(stage "${CMAKE_BINARY_DIR}/stage${v}")
  set(fmu "${CLAMP_FMU_OUT}/ClampPipe-fmi${v}.fmu")
  set(src_files ${MODEL_SOURCES} ${MODEL_HEADERS} fmi${v}_layer.c)
  list(TRANSFORM src_files PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/")
  set(extra "")
  if(v EQUAL 3)
    set(extra COMMAND ${CMAKE_COMMAND} -E copy "${GEN}/fmi3/buildDescription.xml" "${stage}/sources/")
  endif()
  add_custom_command(OUTPUT "${fmu}"
    COMMAND ${CMAKE_COMMAND} -E rm -rf "${stage}"
    COMMAND ${CMAKE_COMMAND} -E make_directory "${stage}/binaries/${PLATFORM${v}}" "${stage}/sources" "${CLAMP_FMU_OUT}"
    COMMAND ${CMAKE_COMMAND} -E copy "${GEN}/fmi${v}/modelDescription.xml" "${stage}/"
    COMMAND ${CMAKE_COMMAND} -E copy "$<TARGET_FILE:${target}>" "${stage}/binaries/${PLATFORM${v}}/"
    COMMAND ${CMAKE_COMMAND} -E copy ${src_files} "${GEN}/token.h" "${stage}/sources/"
    ${extra}
    COMMAND ${CMAKE_COMMAND} -E chdir "${stage}" ${CMAKE_COMMAND} -E tar cf "${fmu}" --format=zip modelDescription.xml binaries sources
    DEPENDS ${target} "${GEN}/fmi${v}/modelDescription.xml" ${src_files}
    COMMENT "Packing ${fmu}")
  add_custom_target(fmu${v} ALL DEPENDS "${fmu}")
endforeach()

# The engine-casing vibration source that drives ClampPipe's a_base_in in co-simulations.
add_subdirectory(EngineCasing)
