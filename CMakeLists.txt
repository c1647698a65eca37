cmake_minimum_required(VERSION 3.22)
project(dbm VERSION 0.1.0 DESCRIPTION "Dynamic Balance Matrices and whole-body balance control" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DBM_BUILD_TESTS "Build the Catch2 tests and register the pytest suite" ON)
option(DBM_BUILD_BENCHMARKS "Build the Google Benchmark executables" ON)
option(DBM_BUILD_PYTHON "Build the dynbal Python extension" OFF)
option(BUILD_SHARED_LIBS "Build libdbm as a shared library" ON)
option(DBM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DBM_SANITIZE_THREAD "Build with ThreadSanitizer (scripts/tsan.sh)" OFF)
option(DBM_BUILD_FUZZERS "Build the libFuzzer harnesses of tests/fuzz (Clang; scripts/fuzz.sh)" OFF)

if(DBM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(DBM_SANITIZE_THREAD)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

if(DBM_BUILD_FUZZERS)
  # libFuzzer ships with Clang only. The library gets the coverage instrumentation of the fuzzer
  # (fuzzer-no-link) and the sanitizers; tests/fuzz links each harness with -fsanitize=fuzzer.
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "DBM_BUILD_FUZZERS needs Clang (e.g. CXX=clang++-14), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Qhull REQUIRED)
find_package(CGAL REQUIRED)
find_package(urdfdom REQUIRED)
# Ipopt (Debian: coinor-libipopt-dev) for the posture generator of dbm::planning; it ships a
# pkg-config file, no CMake package.
find_package(PkgConfig REQUIRED)
# std::thread for the batch calls (checkMotionBatch, balanceMatrices).
find_package(Threads REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

# One library; every source under src/ belongs to it (each module keeps its own folder).
file(GLOB_RECURSE DBM_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
add_library(dbm ${DBM_SOURCES})
add_library(dbm::dbm ALIAS dbm)
set_target_properties(dbm PROPERTIES POSITION_INDEPENDENT_CODE ON VERSION ${PROJECT_VERSION} SOVERSION 0)
target_compile_options(dbm PRIVATE -Wall -Wextra -Wpedantic)
target_include_directories(dbm PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# urdfdom through its imported target (not its urdfdom_LIBRARIES paths), so that a static libdbm's
# export names it and dbmConfig.cmake can find it for the consumer's link.
target_link_libraries(dbm PUBLIC Eigen3::Eigen PRIVATE Qhull::qhull_r CGAL::CGAL urdfdom::urdfdom_model PkgConfig::IPOPT
  Threads::Threads)
target_include_directories(dbm SYSTEM PRIVATE ${IPOPT_INCLUDE_DIRS})

# Where the built-in robot description lives: in the source tree for builds, under share/ once installed.
set(DBM_DATA_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/dbm)
configure_file(cmake/config.hpp.in ${PROJECT_BINARY_DIR}/include/dbm/config.hpp @ONLY)

install(TARGETS dbm EXPORT dbmTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/dbm DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/include/dbm/config.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dbm)
if(EXISTS ${PROJECT_SOURCE_DIR}/data)
  install(DIRECTORY data/ DESTINATION ${DBM_DATA_INSTALL_DIR})
endif()
install(EXPORT dbmTargets NAMESPACE dbm:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dbm)
# A static libdbm leaves its private dependencies to the consumer's link: dbmConfig.cmake must find them.
get_target_property(DBM_LIBRARY_TYPE dbm TYPE)
configure_package_config_file(cmake/dbmConfig.cmake.in ${PROJECT_BINARY_DIR}/dbmConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dbm)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/dbmConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/dbmConfig.cmake ${PROJECT_BINARY_DIR}/dbmConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dbm)
install(FILES package.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/dbm)

if(DBM_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(DBM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DBM_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(DBM_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
