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
  # Each source is copied when it changes (not only when the extension relinks).
  set_target_properties(_dynbal PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/dynbal)
  file(GLOB_RECURSE DBM_PY_SOURCES CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
       ${CMAKE_CURRENT_SOURCE_DIR}/dynbal/*.py ${CMAKE_CURRENT_SOURCE_DIR}/dynbal/*.pyi
       ${CMAKE_CURRENT_SOURCE_DIR}/dynbal/py.typed)
  set(DBM_PY_COPIES "")
  foreach(source IN LISTS DBM_PY_SOURCES)
    set(copy ${PROJECT_BINARY_DIR}/python/${source})
    add_custom_command(OUTPUT ${copy} DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${source}
      COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/${source} ${copy} VERBATIM)
    list(APPEND DBM_PY_COPIES ${copy})
  endforeach()
  add_custom_target(dynbal_python_sources ALL DEPENDS ${DBM_PY_COPIES})
endif()
