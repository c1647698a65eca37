# libFuzzer harnesses (DBM_BUILD_FUZZERS=ON, Clang only; scripts/fuzz.sh builds and runs them).
# Each fuzz_<name>.cpp is one harness, linked with the fuzzer driver and ASan + UBSan against a
# libdbm that the top-level CMakeLists.txt builds with -fsanitize=fuzzer-no-link,address,undefined.
file(GLOB DBM_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(source ${DBM_FUZZ_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE dbm::dbm)
  target_compile_options(${name} PRIVATE -Wall -Wextra -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
