find_package(Catch2 2 REQUIRED)
include(Catch)

# All C++ tests in one executable (one link, fast CI); each tests/cpp/test_*.cpp covers one module.
file(GLOB DBM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/*.cpp)
add_executable(dbm_tests ${DBM_TEST_SOURCES})
target_link_libraries(dbm_tests PRIVATE dbm::dbm Catch2::Catch2)
target_include_directories(dbm_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cpp)
target_compile_definitions(dbm_tests PRIVATE DBM_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
catch_discover_tests(dbm_tests)
# The [threads] cases alone, for the ThreadSanitizer build of scripts/tsan.sh (a small link).
add_executable(dbm_thread_tests EXCLUDE_FROM_ALL cpp/main.cpp cpp/test_threads.cpp)
target_link_libraries(dbm_thread_tests PRIVATE dbm::dbm Catch2::Catch2)
target_include_directories(dbm_thread_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cpp)

# A downstream project that does find_package(dbm) against an install of dbm, once with a shared
# and once with a static libdbm (whose private dependencies the consumer must then link itself).
# The variant this build already is installs this build; the other builds the library alone.
if(NOT DBM_SANITIZE AND NOT DBM_SANITIZE_THREAD)
  foreach(shared ON OFF)
    if(shared)
      set(kind shared)
      set(library_type SHARED_LIBRARY)
    else()
      set(kind static)
      set(library_type STATIC_LIBRARY)
    endif()
    set(installed_build "")
    if((BUILD_SHARED_LIBS AND shared) OR (NOT BUILD_SHARED_LIBS AND NOT shared))
      set(installed_build ${PROJECT_BINARY_DIR})
    endif()
    add_test(NAME consumer_find_package_${kind}
      COMMAND ${CMAKE_COMMAND}
        -DDBM_BINARY_DIR=${installed_build}
        -DDBM_SOURCE_DIR=${PROJECT_SOURCE_DIR}
        -DDBM_SHARED=${shared}
        -DDBM_BUILD_TYPE=${CMAKE_BUILD_TYPE}
        -DDBM_GENERATOR=${CMAKE_GENERATOR}
        -DDBM_LIBRARY_TYPE=${library_type}
        -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
        -DWORK_DIR=${PROJECT_BINARY_DIR}/consumer_test_${kind}
        -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
    set_tests_properties(consumer_find_package_${kind} PROPERTIES TIMEOUT 1200)
  endforeach()
  # examples/: the controller loop, built the same way against an install of this build and run.
  add_test(NAME example_controller_loop
    COMMAND ${CMAKE_COMMAND}
      -DDBM_BINARY_DIR=${PROJECT_BINARY_DIR}
      -DDBM_BUILD_TYPE=${CMAKE_BUILD_TYPE}
      -DCONSUMER_SOURCE_DIR=${PROJECT_SOURCE_DIR}/examples
      -DCONSUMER_EXECUTABLE=controller_loop
      -DWORK_DIR=${PROJECT_BINARY_DIR}/example_test
      -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
endif()

# The Python suite, against the dynbal installed in the interpreter given by DBM_PYTHON.
set(DBM_PYTHON "" CACHE FILEPATH "Python interpreter with dynbal and the test dependencies installed")
if(DBM_PYTHON AND NOT DBM_SANITIZE AND NOT DBM_SANITIZE_THREAD)
  add_test(NAME pytest COMMAND ${DBM_PYTHON} -m pytest -q ${CMAKE_CURRENT_SOURCE_DIR}/python
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
endif()
