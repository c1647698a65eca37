# Installs dbm into a scratch prefix, configures a downstream project against it with
# find_package(dbm), builds it and runs it.
#   DBM_BINARY_DIR   a configured and built dbm tree to install, or empty to build one here:
#   DBM_SOURCE_DIR   then dbm's sources, built as a library only (no tests, benchmarks, Python)
#   DBM_SHARED       ... with BUILD_SHARED_LIBS set to this
#   DBM_BUILD_TYPE   ... and this CMAKE_BUILD_TYPE (the caller's, so that ccache can reuse its objects)
#   DBM_GENERATOR    ... with this generator
#   DBM_LIBRARY_TYPE what the consumer must find dbm::dbm to be: SHARED_LIBRARY or STATIC_LIBRARY
#   CONSUMER_SOURCE_DIR, WORK_DIR (scratch, wiped first)
#   CONSUMER_EXECUTABLE  the consumer's program to run (default: consumer)
if(NOT CONSUMER_EXECUTABLE)
  set(CONSUMER_EXECUTABLE consumer)
endif()
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(rc)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

if(NOT DBM_BINARY_DIR)
  set(DBM_BINARY_DIR ${WORK_DIR}/dbm)
  run("configuring dbm (BUILD_SHARED_LIBS=${DBM_SHARED})" ${CMAKE_COMMAND} -S ${DBM_SOURCE_DIR} -B ${DBM_BINARY_DIR}
    -G ${DBM_GENERATOR} -DCMAKE_BUILD_TYPE=${DBM_BUILD_TYPE} -DBUILD_SHARED_LIBS=${DBM_SHARED}
    -DDBM_BUILD_TESTS=OFF -DDBM_BUILD_BENCHMARKS=OFF -DDBM_BUILD_PYTHON=OFF)
  run("building dbm" ${CMAKE_COMMAND} --build ${DBM_BINARY_DIR} --parallel 2)
endif()

run("cmake --install" ${CMAKE_COMMAND} --install ${DBM_BINARY_DIR} --prefix ${prefix})
# Only the scratch prefix: the consumer must find dbm's own dependencies through dbmConfig.cmake.
run("configuring the consumer" ${CMAKE_COMMAND} -S ${CONSUMER_SOURCE_DIR} -B ${WORK_DIR}/build
  -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=${DBM_BUILD_TYPE} -DDBM_LIBRARY_TYPE=${DBM_LIBRARY_TYPE})
run("building the consumer" ${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run("running the consumer" ${WORK_DIR}/build/${CONSUMER_EXECUTABLE})
message(STATUS "${out}")
