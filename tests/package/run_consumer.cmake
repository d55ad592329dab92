# run_consumer.cmake — driven by the CTest test package.find_package_consumer (cmake -P).
# Inputs (-D): SWC_BUILD_DIR, WORK_DIR, CONSUMER_SOURCE_DIR, GENERATOR, CXX_COMPILER, BUILD_TYPE.
# Steps: wipe WORK_DIR; cmake --install SWC_BUILD_DIR into WORK_DIR/prefix; configure and build
# CONSUMER_SOURCE_DIR against that prefix only; run the consumer. Any failing step fails the test.
foreach(var SWC_BUILD_DIR WORK_DIR CONSUMER_SOURCE_DIR GENERATOR CXX_COMPILER BUILD_TYPE)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "run_consumer.cmake: -D${var}=... is required")
  endif()
endforeach()

set(prefix ${WORK_DIR}/prefix)
set(consumer_build ${WORK_DIR}/build)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

function(run_step name)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " cmdline "${ARGN}")
    message(FATAL_ERROR "package test: step '${name}' failed (exit ${rc})\n"
                        "command: ${cmdline}\n--- stdout ---\n${out}\n--- stderr ---\n${err}")
  endif()
  message(STATUS "package test: ${name}: ok")
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

run_step(install ${CMAKE_COMMAND} --install ${SWC_BUILD_DIR} --prefix ${prefix}
         --config ${BUILD_TYPE})
run_step(configure ${CMAKE_COMMAND} -S ${CONSUMER_SOURCE_DIR} -B ${consumer_build}
         -G ${GENERATOR} -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DCMAKE_CXX_COMPILER=${CXX_COMPILER}
         -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
run_step(build ${CMAKE_COMMAND} --build ${consumer_build} --config ${BUILD_TYPE})
run_step(run ${consumer_build}/swc_consumer)
message(STATUS "package test: consumer said: ${step_output}")
