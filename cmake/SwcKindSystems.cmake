# What the build compiles for the systems of the model kinds (swc/registry/kind_system.h).
#
# A registration file lib/src/registry/kinds/<kind>.cc ends with one line per system, at the start
# of a line (clang-format may wrap it; whitespace does not matter):
#   SWC_KIND_SYSTEM(FiveLinkSystem, "swc/hybrid/five_link_system.h", BATCH_KERNELS | ORBIT_TOOLS)
#   SWC_KIND_SYSTEM_CHARTS(CompassSystem, "swc/hybrid/compass_charts.h", CompassCanonicalChart,
#                          CompassTouchdownChart)
# SYS and the charts are type names in namespace swc; the header is the one that defines them.
#
#   swc_scan_kind_systems(FILE...)       parses the lines (a malformed one stops the configuration,
#                                        naming its file); sets SWC_KIND_SYSTEMS (in file order) and
#                                        per system SWC_KS_<SYS>_{HEADER,PARTS,CHARTS,FILE,STEM}
#   swc_kind_kernel_sources(OUT DIR [SYS...])    the batch kernel translation units of the
#                                        BATCH_KERNELS systems (or of the given ones), with their
#                                        instruction-set flags (source properties of the calling
#                                        directory)
#   swc_kind_instance_sources(OUT DIR)   the orbit-tool instance translation units
#   swc_kind_headers(INCLUDE_DIR)        swc/kind_kernels.h and swc/kind_instances.h
# Files are rewritten only when their text changes, so a re-configuration recompiles nothing that
# did not change. Every scanned file is a configure dependency: a new line reconfigures the build.

set(SWC_KIND_SYSTEMS_TEMPLATES ${CMAKE_CURRENT_LIST_DIR}/../lib/src/registry)

function(swc_scan_kind_systems)
  set(systems "")
  foreach(file ${ARGN})
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${file})
    file(READ ${file} text)
    get_filename_component(name ${file} NAME)
    string(REGEX MATCHALL "\nSWC_KIND_SYSTEM[A-Z_]*\\([^)]*\\)" lines "\n${text}")
    string(REGEX MATCHALL "\nSWC_KIND_SYSTEM" starts "\n${text}")
    list(LENGTH lines n_lines)
    list(LENGTH starts n_starts)
    if(NOT n_lines EQUAL n_starts)
      message(FATAL_ERROR "${file}: a line starting with SWC_KIND_SYSTEM has no closing ')'")
    endif()
    foreach(line ${lines})
      string(REGEX REPLACE "[ \t\r\n]+" "" line "${line}")
      set(id "[A-Za-z_][A-Za-z0-9_]*")
      set(header "\"([A-Za-z0-9_./-]+)\"")
      if(line MATCHES "^SWC_KIND_SYSTEM\\((${id}),${header},([A-Z_|]+)\\)$")
        set(sys ${CMAKE_MATCH_1})
        if(DEFINED SWC_KS_${sys}_HEADER)
          message(FATAL_ERROR "${file}: SWC_KIND_SYSTEM(${sys}, ...) given twice (also in "
                              "${SWC_KS_${sys}_FILE})")
        endif()
        set(SWC_KS_${sys}_HEADER ${CMAKE_MATCH_2})
        string(REPLACE "|" ";" parts "${CMAKE_MATCH_3}")
        foreach(part ${parts})
          if(NOT part MATCHES "^(BATCH_KERNELS|ORBIT_TOOLS)$")
            message(FATAL_ERROR "${file}: SWC_KIND_SYSTEM(${sys}, ...): '${part}' is not one of "
                                "BATCH_KERNELS, ORBIT_TOOLS")
          endif()
        endforeach()
        set(SWC_KS_${sys}_PARTS ${parts})
      elseif(line MATCHES "^SWC_KIND_SYSTEM_CHARTS\\((${id}),${header},(${id}),(${id})\\)$")
        set(sys ${CMAKE_MATCH_1})
        list(APPEND SWC_KS_${sys}_CHART_HEADERS ${CMAKE_MATCH_2})
        list(APPEND SWC_KS_${sys}_CHARTS "${CMAKE_MATCH_3}|${CMAKE_MATCH_4}")
      else()
        message(FATAL_ERROR "${file}: cannot read '${line}': expected SWC_KIND_SYSTEM(Sys, "
                            "\"header.h\", BATCH_KERNELS | ORBIT_TOOLS) or "
                            "SWC_KIND_SYSTEM_CHARTS(Sys, \"header.h\", SquareChart, ProblemChart)")
      endif()
      if(NOT sys IN_LIST systems)
        list(APPEND systems ${sys})
        set(SWC_KS_${sys}_FILE ${name})
        # CompassSystem -> compass_system: the stem of its generated files.
        string(REGEX REPLACE "([a-z0-9])([A-Z])" "\\1_\\2" stem "${sys}")
        string(TOLOWER "${stem}" stem)
        set(SWC_KS_${sys}_STEM ${stem})
      endif()
    endforeach()
  endforeach()
  foreach(sys ${systems})
    if(SWC_KS_${sys}_CHARTS AND NOT DEFINED SWC_KS_${sys}_HEADER)
      message(FATAL_ERROR "${SWC_KS_${sys}_FILE}: SWC_KIND_SYSTEM_CHARTS(${sys}, ...) without a "
                          "SWC_KIND_SYSTEM(${sys}, ...) line naming its header")
    endif()
    foreach(key HEADER PARTS CHARTS CHART_HEADERS FILE STEM)
      set(SWC_KS_${sys}_${key} "${SWC_KS_${sys}_${key}}" PARENT_SCOPE)
    endforeach()
  endforeach()
  set(SWC_KIND_SYSTEMS ${systems} PARENT_SCOPE)
endfunction()

function(swc_kind_kernel_sources out dir)
  set(systems ${ARGN})
  if(NOT systems)
    foreach(sys ${SWC_KIND_SYSTEMS})
      if("BATCH_KERNELS" IN_LIST SWC_KS_${sys}_PARTS)
        list(APPEND systems ${sys})
      endif()
    endforeach()
  endif()
  set(sources "")
  foreach(sys ${systems})
    if(NOT "BATCH_KERNELS" IN_LIST SWC_KS_${sys}_PARTS)
      message(FATAL_ERROR "swc_kind_kernel_sources: ${sys} has no SWC_KIND_SYSTEM line with "
                          "BATCH_KERNELS")
    endif()
    set(SWC_KERNEL_SYSTEM ${sys})
    set(SWC_KERNEL_HEADER ${SWC_KS_${sys}_HEADER})
    set(SWC_KERNEL_KIND_FILE ${SWC_KS_${sys}_FILE})
    foreach(isa avx2 avx512)
      if(isa STREQUAL "avx2")
        set(SWC_KERNEL_ISA IsaAvx2)
        set(SWC_KERNEL_W 4)
        set(flags -mavx2 -mfma)
      else()
        set(SWC_KERNEL_ISA IsaAvx512)
        set(SWC_KERNEL_W 8)
        # SWC_AVX512_KERNEL_FLAGS (top-level CMakeLists.txt): the ISA, and with GCC 12 the
        # warnings its own avx512fintrin.h raises (GCC bug 105593), not about swc code.
        set(flags ${SWC_AVX512_KERNEL_FLAGS})
      endif()
      set(source ${dir}/batch_kernel_${SWC_KS_${sys}_STEM}_${isa}.cc)
      configure_file(${SWC_KIND_SYSTEMS_TEMPLATES}/batch_kernel_system.cc.in ${source} @ONLY)
      set_source_files_properties(${source} PROPERTIES SKIP_PRECOMPILE_HEADERS ON
                                  COMPILE_OPTIONS "${flags}")
      list(APPEND sources ${source})
    endforeach()
  endforeach()
  set(${out} ${sources} PARENT_SCOPE)
endfunction()

function(swc_kind_instance_sources out dir)
  set(sources "")
  foreach(sys ${SWC_KIND_SYSTEMS})
    set(lines "")
    if("ORBIT_TOOLS" IN_LIST SWC_KS_${sys}_PARTS)
      string(APPEND lines "SWC_ORBIT_TOOL_INSTANCES(, ::swc::${sys})\n")
    endif()
    foreach(pair ${SWC_KS_${sys}_CHARTS})
      string(REPLACE "|" ";" charts "${pair}")
      list(GET charts 0 square)
      list(GET charts 1 problem)
      string(APPEND lines "SWC_ORBIT_TOOL_CHART_INSTANCES(, ::swc::${sys}, ::swc::${square},\n"
                          "                               ::swc::${problem})\n")
    endforeach()
    if(lines)
      set(SWC_INSTANCE_SYSTEM ${sys})
      set(SWC_INSTANCE_KIND_FILE ${SWC_KS_${sys}_FILE})
      set(SWC_INSTANCE_LINES "${lines}")
      set(source ${dir}/instances_${SWC_KS_${sys}_STEM}.cc)
      configure_file(${SWC_KIND_SYSTEMS_TEMPLATES}/instances_system.cc.in ${source} @ONLY)
      list(APPEND sources ${source})
    endif()
  endforeach()
  set(${out} ${sources} PARENT_SCOPE)
endfunction()

function(swc_kind_headers include_dir)
  string(CONCAT generated
         "// Generated by lib/CMakeLists.txt (cmake/SwcKindSystems.cmake) from the\n"
         "// SWC_KIND_SYSTEM lines of lib/src/registry/kinds/*.cc: do not edit.\n")
  set(kernel_includes "")
  set(kernel_lines "")
  set(instance_includes "")
  set(instance_lines "")
  set(instance_systems "")
  foreach(sys ${SWC_KIND_SYSTEMS})
    set(from "  // ${SWC_KS_${sys}_FILE}")
    if("BATCH_KERNELS" IN_LIST SWC_KS_${sys}_PARTS)
      list(APPEND kernel_includes ${SWC_KS_${sys}_HEADER})
      string(APPEND kernel_lines "SWC_DECLARE_BATCH_KERNELS(${sys})${from}\n")
    endif()
    if("ORBIT_TOOLS" IN_LIST SWC_KS_${sys}_PARTS)
      list(APPEND instance_includes ${SWC_KS_${sys}_HEADER})
      string(APPEND instance_lines "  SWC_ORBIT_TOOL_INSTANCES(PREFIX, ::swc::${sys}) \\\n")
      string(APPEND instance_systems "//   ${sys} (${SWC_KS_${sys}_FILE})\n")
    endif()
    set(i 0)
    foreach(pair ${SWC_KS_${sys}_CHARTS})
      list(GET SWC_KS_${sys}_CHART_HEADERS ${i} chart_header)
      math(EXPR i "${i} + 1")
      list(APPEND instance_includes ${SWC_KS_${sys}_HEADER} ${chart_header})
      string(REPLACE "|" ";" charts "${pair}")
      list(GET charts 0 square)
      list(GET charts 1 problem)
      string(APPEND instance_lines "  SWC_ORBIT_TOOL_CHART_INSTANCES(PREFIX, ::swc::${sys}, "
                                   "::swc::${square}, ::swc::${problem}) \\\n")
      string(APPEND instance_systems
             "//   ${sys} in ${square} and ${problem} (${SWC_KS_${sys}_FILE})\n")
    endforeach()
  endforeach()
  foreach(list_name kernel_includes instance_includes)
    list(REMOVE_DUPLICATES ${list_name})
    set(text "")
    foreach(h ${${list_name}})
      string(APPEND text "#include \"${h}\"\n")
    endforeach()
    set(${list_name}_text "${text}")
  endforeach()

  file(CONFIGURE OUTPUT ${include_dir}/swc/kind_kernels.h CONTENT
"// swc/kind_kernels.h — the declarations of the library's compiled batch step kernels, one pair
// (AVX2 + FMA at width 4, AVX-512F at width 8) per system registered with BATCH_KERNELS
// (swc/registry/kind_system.h), defined in the generated batch_kernel_<system>_<isa>.cc.
// swc/integrate/batch.h includes this header, so every batched call on one of these systems sees
// its kernels (argument-dependent lookup of library_batch_step) and runs them.
${generated}#pragma once

${kernel_includes_text}#include \"swc/integrate/step_block.h\"

namespace swc {
${kernel_lines}}  // namespace swc
" @ONLY)
  file(CONFIGURE OUTPUT ${include_dir}/swc/kind_instances.h CONTENT
"// swc/kind_instances.h — the systems whose orbit tools the library compiles once, registered
// with ORBIT_TOOLS or SWC_KIND_SYSTEM_CHARTS (swc/registry/kind_system.h):
${instance_systems}// and SWC_KIND_ORBIT_TOOL_INSTANCES(PREFIX), their instances (SWC_ORBIT_TOOL_INSTANCES and
// SWC_ORBIT_TOOL_CHART_INSTANCES of swc/orbits/instances.h, which includes this header and
// declares them extern; the generated instances_<system>.cc define them).
${generated}#pragma once

${instance_includes_text}
#define SWC_KIND_ORBIT_TOOL_INSTANCES(PREFIX) \\
${instance_lines}  /* end */
" @ONLY)
endfunction()
