# The dynbal extension module: one binding file per library module, all under python/src.
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
file(GLOB DBM_BINDING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(_dynbal ${DBM_BINDING_SOURCES})
target_link_libraries(_dynbal PRIVATE dbm::dbm)
if(SKBUILD)
  install(TARGETS _dynbal DESTINATION dynbal)
  if(EXISTS ${PROJECT_SOURCE_DIR}/data)
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION dynbal/data)
  endif()
else()
  # Developer layout: <build>/python/dynbal holds the pure-Python sources and the extension,
  # so PYTHONPATH=<build>/python imports the freshly built package without pip.
  set_target_properties(_dynbal PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/dynbal)
  add_custom_command(TARGET _dynbal POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E copy_directory ${CMAKE_CURRENT_SOURCE_DIR}/dynbal ${PROJECT_BINARY_DIR}/python/dynbal)
endif()
