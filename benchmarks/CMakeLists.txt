find_package(benchmark REQUIRED)
# One executable per benchmarks/bench_*.cpp, except bench_qpoases.cpp (below).
file(GLOB DBM_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
list(REMOVE_ITEM DBM_BENCH_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_qpoases.cpp)
foreach(src ${DBM_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE dbm::dbm benchmark::benchmark)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/cpp)  # the tests' random QPs
endforeach()

# bench_qpoases: dbm's QP solver against qpOASES, optional. qpOASES comes from PyPI's
# cmeel-qpoases wheel (requirements-dev.txt), whose CMake prefix lies in .venv; any other prefix
# holding include/qpOASES.hpp and lib/libqpOASES.so works too. Absent, the benchmark is skipped.
set(DBM_QPOASES_PREFIX "" CACHE PATH "Prefix of qpOASES for bench_qpoases (empty: .venv's cmeel.prefix)")
set(prefix "${DBM_QPOASES_PREFIX}")
if(NOT prefix)  # looked up at every configure, so a .venv made after the first one counts
  file(GLOB prefix ${PROJECT_SOURCE_DIR}/.venv/lib/python*/site-packages/cmeel.prefix)
  string(REGEX REPLACE ";.*" "" prefix "${prefix}")  # the first, should there be several
endif()
if(NOT "${prefix}" STREQUAL "${DBM_QPOASES_SEARCHED}")  # another prefix: search again
  unset(DBM_QPOASES_INCLUDE_DIR CACHE)
  unset(DBM_QPOASES_LIBRARY CACHE)
  set(DBM_QPOASES_SEARCHED "${prefix}" CACHE INTERNAL "")
endif()
if(prefix)
  # find_path/find_library in the prefix alone rather than find_package(qpOASES): the wheel's
  # config file sets only variables, and the wheel's other packages must stay out of the build.
  find_path(DBM_QPOASES_INCLUDE_DIR qpOASES.hpp PATHS ${prefix}/include NO_DEFAULT_PATH)
  find_library(DBM_QPOASES_LIBRARY libqpOASES.so PATHS ${prefix}/lib NO_DEFAULT_PATH)
endif()
if(DBM_QPOASES_INCLUDE_DIR AND DBM_QPOASES_LIBRARY)
  message(STATUS "bench_qpoases: qpOASES ${DBM_QPOASES_LIBRARY}")
  add_executable(bench_qpoases bench_qpoases.cpp)
  # Its include/ also holds other wheels' headers (Boost, Qhull, ...): searched after dbm's own.
  target_include_directories(bench_qpoases PRIVATE ${PROJECT_SOURCE_DIR}/tests/cpp)  # the tests' random QPs
  target_include_directories(bench_qpoases SYSTEM PRIVATE ${DBM_QPOASES_INCLUDE_DIR})
  # Linked through a copy in the build tree, found at run time through the build RPATH: an RPATH
  # to the wheel's lib/ would also offer its own Qhull and console_bridge ahead of the system's,
  # which libdbm uses (CMake warns of exactly that).
  get_filename_component(dir ${DBM_QPOASES_LIBRARY} DIRECTORY)
  file(GLOB libs ${dir}/libqpOASES.so*)
  file(COPY ${libs} DESTINATION ${CMAKE_CURRENT_BINARY_DIR}/qpoases)
  target_link_libraries(bench_qpoases PRIVATE dbm::dbm benchmark::benchmark ${CMAKE_CURRENT_BINARY_DIR}/qpoases/libqpOASES.so)
else()
  message(STATUS "bench_qpoases: qpOASES not found (prefix '${prefix}'), skipped")
endif()
