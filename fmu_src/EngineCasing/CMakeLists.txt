# EngineCasing FMU: the engine-casing vibration source, built from ../CMakeLists.txt with
# add_subdirectory (which gives FMI_HEADERS_DIR, CLAMP_FMU_OUT, CLAMP_VERSION, PLATFORM2/3).
# Packs EngineCasing-fmi2.fmu and EngineCasing-fmi3.fmu (Model Exchange + Co-Simulation,
# binary and sources) into CLAMP_FMU_OUT.
if(NOT DEFINED PLATFORM2 OR NOT FMI_HEADERS_DIR)
  message(FATAL_ERROR "configure fmu_src/ (the top CMakeLists.txt), not fmu_src/EngineCasing/")
endif()

set(CASING_SOURCES model.c instance.c state_codec.c)
set(CASING_HEADERS config.h model.h instance.h state_codec.h)

# The instantiation token: a UUID made from a hash of this folder's sources.
set(hash_input "")
foreach(f ${CASING_SOURCES} ${CASING_HEADERS} fmi2_layer.c fmi3_layer.c)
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

set(CASING_GEN "${CMAKE_CURRENT_BINARY_DIR}/generated")
configure_file(token.h.in "${CASING_GEN}/token.h" @ONLY)
configure_file(modelDescription_fmi2.xml.in "${CASING_GEN}/fmi2/modelDescription.xml" @ONLY)
configure_file(modelDescription_fmi3.xml.in "${CASING_GEN}/fmi3/modelDescription.xml" @ONLY)
configure_file(buildDescription.xml.in "${CASING_GEN}/fmi3/buildDescription.xml" @ONLY)

foreach(v 2 3)
  set(target EngineCasing_fmi${v})
  add_library(${target} SHARED ${CASING_SOURCES} fmi${v}_layer.c)
  set_target_properties(${target} PROPERTIES
    OUTPUT_NAME EngineCasing PREFIX ""
    LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/bin${v}"
    C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
    C_VISIBILITY_PRESET hidden)
  target_include_directories(${target} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}" "${CASING_GEN}" "${FMI_HEADERS_DIR}")
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror)
  target_link_libraries(${target} PRIVATE m)

  # stage and zip the FMU
  set(stage "${CMAKE_CURRENT_BINARY_DIR}/stage${v}")
  set(fmu "${CLAMP_FMU_OUT}/EngineCasing-fmi${v}.fmu")
  set(src_files ${CASING_SOURCES} ${CASING_HEADERS} fmi${v}_layer.c)
  list(TRANSFORM src_files PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/")
  set(extra "")
  if(v EQUAL 3)
    set(extra COMMAND ${CMAKE_COMMAND} -E copy "${CASING_GEN}/fmi3/buildDescription.xml" "${stage}/sources/")
  endif()
  add_custom_command(OUTPUT "${fmu}"
    COMMAND ${CMAKE_COMMAND} -E rm -rf "${stage}"
    COMMAND ${CMAKE_COMMAND} -E make_directory "${stage}/binaries/${PLATFORM${v}}" "${stage}/sources" "${CLAMP_FMU_OUT}"
    COMMAND ${CMAKE_COMMAND} -E copy "${CASING_GEN}/fmi${v}/modelDescription.xml" "${stage}/"
    COMMAND ${CMAKE_COMMAND} -E copy "$<TARGET_FILE:${target}>" "${stage}/binaries/${PLATFORM${v}}/"
    COMMAND ${CMAKE_COMMAND} -E copy ${src_files} "${CASING_GEN}/token.h" "${stage}/sources/"
    ${extra}
    COMMAND ${CMAKE_COMMAND} -E chdir "${stage}" ${CMAKE_COMMAND} -E tar cf "${fmu}" --format=zip modelDescription.xml binaries sources
    DEPENDS ${target} "${CASING_GEN}/fmi${v}/modelDescription.xml" ${src_files}
    COMMENT "Packing ${fmu}")
  add_custom_target(casing_fmu${v} ALL DEPENDS "${fmu}")
endforeach()
