# add_fmu: build one model's FMI 2.0 and FMI 3.0 binaries from its own sources and the shared
# ones in common/, and pack each into an FMU (Model Exchange + Co-Simulation, binary and sources).
#
#   add_fmu(MODEL <modelIdentifier> SOURCES <model .c files> HEADERS <model .h files>)
#
# Called from the model's folder, which holds the files listed (config.h, model.h, instance.h and
# the model's sources: common/model_interface.h) and the templates modelDescription_fmi2.xml.in and
# modelDescription_fmi3.xml.in; they may use @TOKEN@, @VERSION@ and any variable the caller sets.
# Needs FMI_HEADERS_DIR, CLAMP_FMU_OUT and CLAMP_VERSION (fmu_src/CMakeLists.txt).
#
# One list of sources serves for all of it: the binaries, the FMU's flat sources/ folder, the
# FMI 2.0 <SourceFiles> of modelDescription.xml (written over whatever the template lists) and the
# FMI 3.0 buildDescription.xml, so that an importer (fmpy) can rebuild each FMU from its sources.
# The instantiation token is a hash of the model's and the shared sources and headers.

set(FMU_COMMON_DIR "${CMAKE_CURRENT_LIST_DIR}")
set(FMU_COMMON_SOURCES fmu_instance.c fmu_log.c state_frame.c)
set(FMU_COMMON_HEADERS fmu_common.h fmu_instance.h model_interface.h state_frame.h glibc_compat.h)

if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set(FMU_PLATFORM2 "linux64")
  set(FMU_PLATFORM3 "x86_64-linux")
else()
  set(FMU_PLATFORM2 "${CMAKE_SYSTEM_PROCESSOR}-linux")
  set(FMU_PLATFORM3 "${CMAKE_SYSTEM_PROCESSOR}-linux")
endif()

# <File name=".."/> (FMI 2) or <SourceFile name=".."/> (FMI 3) lines, one per source
function(_fmu_source_elements out element)
  set(xml "")
  foreach(f ${ARGN})
    string(APPEND xml "\n      <${element} name=\"${f}\"/>")
  endforeach()
  set(${out} "${xml}" PARENT_SCOPE)
endfunction()

function(add_fmu)
  cmake_parse_arguments(FMU "" "MODEL" "SOURCES;HEADERS" ${ARGN})
  if(NOT FMU_MODEL OR NOT FMU_SOURCES)
    message(FATAL_ERROR "add_fmu(MODEL <identifier> SOURCES <.c files> HEADERS <.h files>)")
  endif()
  set(MODEL "${FMU_MODEL}")
  string(TOUPPER "${MODEL}" MODEL_UPPER)
  set(model_dir "${CMAKE_CURRENT_SOURCE_DIR}")
  set(gen "${CMAKE_CURRENT_BINARY_DIR}/generated")

  list(TRANSFORM FMU_SOURCES PREPEND "${model_dir}/" OUTPUT_VARIABLE model_sources)
  list(TRANSFORM FMU_HEADERS PREPEND "${model_dir}/" OUTPUT_VARIABLE model_headers)
  list(TRANSFORM FMU_COMMON_SOURCES PREPEND "${FMU_COMMON_DIR}/" OUTPUT_VARIABLE common_sources)
  list(TRANSFORM FMU_COMMON_HEADERS PREPEND "${FMU_COMMON_DIR}/" OUTPUT_VARIABLE common_headers)
  set(layers "${FMU_COMMON_DIR}/fmi2_layer.c" "${FMU_COMMON_DIR}/fmi3_layer.c")

  # The instantiation token: a UUID made from a hash of everything that is compiled in.
  set(hashed ${model_sources} ${model_headers} ${common_sources} ${common_headers} ${layers})
  set(hash_input "")
  foreach(f ${hashed})
    file(READ "${f}" content)
    string(APPEND hash_input "${content}")
  endforeach()
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${hashed})
  string(SHA256 digest "${hash_input}")
  string(SUBSTRING "${digest}" 0 8 p1)
  string(SUBSTRING "${digest}" 8 4 p2)
  string(SUBSTRING "${digest}" 12 4 p3)
  string(SUBSTRING "${digest}" 16 4 p4)
  string(SUBSTRING "${digest}" 20 12 p5)
  set(TOKEN "{${p1}-${p2}-${p3}-${p4}-${p5}}")
  set(VERSION "${CLAMP_VERSION}")

  configure_file("${FMU_COMMON_DIR}/token.h.in" "${gen}/token.h" @ONLY)
  configure_file("${model_dir}/modelDescription_fmi3.xml.in" "${gen}/fmi3/modelDescription.xml" @ONLY)
  _fmu_source_elements(SOURCE_FILES_FMI3 SourceFile ${FMU_SOURCES} ${FMU_COMMON_SOURCES} fmi3_layer.c)
  configure_file("${FMU_COMMON_DIR}/buildDescription.xml.in" "${gen}/fmi3/buildDescription.xml" @ONLY)

  # FMI 2.0: the sources are listed in modelDescription.xml, in each <SourceFiles> block
  _fmu_source_elements(files2 File ${FMU_SOURCES} ${FMU_COMMON_SOURCES} fmi2_layer.c)
  set(template2 "${model_dir}/modelDescription_fmi2.xml.in")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${template2}")
  file(READ "${template2}" md2)
  string(CONFIGURE "${md2}" md2 @ONLY)
  string(REGEX REPLACE "<SourceFiles>([^<]|<File[^>]*>|<!--[^>]*-->)*</SourceFiles>"
         "<SourceFiles>${files2}\n    </SourceFiles>" md2 "${md2}")
  string(FIND "${md2}" "<File name=\"fmi2_layer.c\"/>" found)
  if(found EQUAL -1)
    message(FATAL_ERROR "${template2}: no <SourceFiles> block for add_fmu to fill in")
  endif()
  file(WRITE "${gen}/fmi2/modelDescription.xml.new" "${md2}")
  configure_file("${gen}/fmi2/modelDescription.xml.new" "${gen}/fmi2/modelDescription.xml" COPYONLY)

  foreach(v 2 3)
    set(target ${MODEL}_fmi${v})
    add_library(${target} SHARED ${model_sources} ${common_sources} "${FMU_COMMON_DIR}/fmi${v}_layer.c")
    set_target_properties(${target} PROPERTIES
      OUTPUT_NAME ${MODEL} PREFIX ""
      LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/bin${v}"
      C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
      C_VISIBILITY_PRESET hidden)
    # the model's folder first: "config.h", "model.h", "instance.h" are the model's own
    target_include_directories(${target} PRIVATE "${model_dir}" "${FMU_COMMON_DIR}" "${gen}" "${FMI_HEADERS_DIR}")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror)
    target_compile_definitions(${target} PRIVATE FMU_GLIBC_COMPAT=1)   # glibc_compat.h: loads on glibc >= 2.17
    target_link_libraries(${target} PRIVATE m)

    # stage and zip the FMU; sources/ is flat
    set(stage "${CMAKE_CURRENT_BINARY_DIR}/stage${v}")
    set(fmu "${CLAMP_FMU_OUT}/${MODEL}-fmi${v}.fmu")
    set(src_files ${model_sources} ${model_headers} ${common_sources} ${common_headers}
                  "${FMU_COMMON_DIR}/fmi${v}_layer.c" "${gen}/token.h")
    set(described "${gen}/fmi${v}/modelDescription.xml")
    if(v EQUAL 3)
      list(APPEND src_files "${gen}/fmi3/buildDescription.xml")
    endif()
    add_custom_command(OUTPUT "${fmu}"
      COMMAND ${CMAKE_COMMAND} -E rm -rf "${stage}"
      COMMAND ${CMAKE_COMMAND} -E make_directory "${stage}/binaries/${FMU_PLATFORM${v}}" "${stage}/sources" "${CLAMP_FMU_OUT}"
      COMMAND ${CMAKE_COMMAND} -E copy "${described}" "${stage}/"
      COMMAND ${CMAKE_COMMAND} -E copy "$<TARGET_FILE:${target}>" "${stage}/binaries/${FMU_PLATFORM${v}}/"
      COMMAND ${CMAKE_COMMAND} -E copy ${src_files} "${stage}/sources/"
      COMMAND ${CMAKE_COMMAND} -E chdir "${stage}" ${CMAKE_COMMAND} -E tar cf "${fmu}" --format=zip modelDescription.xml binaries sources
      DEPENDS ${target} "${described}" ${src_files}
      COMMENT "Packing ${fmu}")
    add_custom_target(${MODEL}_fmu${v} ALL DEPENDS "${fmu}")
  endforeach()
endfunction()
