find_package(benchmark REQUIRED)
# One executable per benchmarks/bench_*.cpp.
file(GLOB DBM_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${DBM_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE dbm::dbm benchmark::benchmark)
endforeach()
