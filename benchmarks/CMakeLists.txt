find_package(benchmark REQUIRED)
# One executable per benchmarks/bench_*.cpp, except those of peer libraries (below).
file(GLOB DBM_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
list(REMOVE_ITEM DBM_BENCH_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_qpoases.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/bench_dynamics_pinocchio.cpp)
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
# The prefix of .venv's cmeel wheels, looked up at every configure, so a .venv made after the
# first one counts (the first, should there be several).
file(GLOB DBM_VENV_CMEEL_PREFIX ${PROJECT_SOURCE_DIR}/.venv/lib/python*/site-packages/cmeel.prefix)
string(REGEX REPLACE ";.*" "" DBM_VENV_CMEEL_PREFIX "${DBM_VENV_CMEEL_PREFIX}")
set(prefix "${DBM_QPOASES_PREFIX}")
if(NOT prefix)
  set(prefix "${DBM_VENV_CMEEL_PREFIX}")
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

# bench_dynamics_pinocchio: Pinocchio's C++ on bench_dynamics' operations, optional. Pinocchio
# comes from PyPI's pin wheel (requirements-dev.txt), whose cmeel prefix lies in .venv; any
# other prefix holding include/pinocchio and lib/libpinocchio_parsers.so works too. Absent, the
# benchmark is skipped.
set(DBM_PINOCCHIO_PREFIX "" CACHE PATH "Prefix of Pinocchio for bench_dynamics_pinocchio (empty: .venv's cmeel.prefix)")
set(prefix "${DBM_PINOCCHIO_PREFIX}")
if(NOT prefix)
  set(prefix "${DBM_VENV_CMEEL_PREFIX}")
endif()
if(NOT "${prefix}" STREQUAL "${DBM_PINOCCHIO_SEARCHED}")  # another prefix: search again
  unset(DBM_PINOCCHIO_INCLUDE_DIR CACHE)
  unset(DBM_PINOCCHIO_PARSERS_LIBRARY CACHE)
  unset(DBM_PINOCCHIO_DEFAULT_LIBRARY CACHE)
  set(DBM_PINOCCHIO_SEARCHED "${prefix}" CACHE INTERNAL "")
endif()
if(prefix)
  # Not find_package(pinocchio): its config finds the wheel's Boost, urdfdom and coal, which would
  # then meet the system's copies that libdbm is built with.
  find_path(DBM_PINOCCHIO_INCLUDE_DIR pinocchio/algorithm/crba.hpp PATHS ${prefix}/include NO_DEFAULT_PATH)
  find_library(DBM_PINOCCHIO_PARSERS_LIBRARY libpinocchio_parsers.so PATHS ${prefix}/lib NO_DEFAULT_PATH)
  find_library(DBM_PINOCCHIO_DEFAULT_LIBRARY libpinocchio_default.so PATHS ${prefix}/lib NO_DEFAULT_PATH)
endif()
if(DBM_PINOCCHIO_INCLUDE_DIR AND DBM_PINOCCHIO_PARSERS_LIBRARY AND DBM_PINOCCHIO_DEFAULT_LIBRARY)
  message(STATUS "bench_dynamics_pinocchio: Pinocchio ${DBM_PINOCCHIO_PARSERS_LIBRARY}")
  add_executable(bench_dynamics_pinocchio bench_dynamics_pinocchio.cpp)
  # The algorithms are compiled here from Pinocchio's headers (templates), with the flags dbm is
  # built with; the wheel's include/ also brings the Boost headers its libraries were built with.
  # Its definitions are those of the wheel's pinocchioTargets.cmake.
  target_include_directories(bench_dynamics_pinocchio SYSTEM PRIVATE ${DBM_PINOCCHIO_INCLUDE_DIR})
  target_compile_definitions(bench_dynamics_pinocchio PRIVATE
    BOOST_MPL_LIMIT_LIST_SIZE=30 BOOST_MPL_LIMIT_VECTOR_SIZE=30 BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS
    BOOST_FUSION_INVOKE_MAX_ARITY=12 PINOCCHIO_WITH_URDFDOM
    DBM_HUMANOID_URDF_SOURCE="${PROJECT_SOURCE_DIR}/data/robots/humanoid.urdf")
  # Only the URDF parser is linked, in place: the wheel's lib/ (on the build RPATH) also holds the
  # urdfdom, Boost and coal it needs. Unlike bench_qpoases this executable does not load libdbm,
  # so the wheel's Qhull and urdfdom cannot shadow the system's for it.
  target_link_libraries(bench_dynamics_pinocchio PRIVATE Eigen3::Eigen benchmark::benchmark
    ${DBM_PINOCCHIO_PARSERS_LIBRARY} ${DBM_PINOCCHIO_DEFAULT_LIBRARY})
else()
  message(STATUS "bench_dynamics_pinocchio: Pinocchio not found (prefix '${prefix}'), skipped")
endif()
