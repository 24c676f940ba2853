# The `mgcd` Python module: pybind11 bindings over mgcd::io (and through it dem and core), and the
# pure-Python part of the package (python/mgcd/). The build tree's python/ folder is a usable
# package root (PYTHONPATH=build/release/python); `cmake --install` puts the package into
# MGCD_PYTHON_INSTALL_DIR under the prefix.
pybind11_add_module(mgcd_python MODULE NO_EXTRAS
  src/arrays.cpp
  src/detect.cpp
  src/module.cpp
  src/scenario.cpp
  src/simulation.cpp
  src/spheres.cpp
)
set_target_properties(mgcd_python PROPERTIES
  OUTPUT_NAME _mgcd
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/mgcd)
target_link_libraries(mgcd_python PRIVATE mgcd::io mgcd_warnings mgcd_fp)
target_compile_definitions(mgcd_python PRIVATE MGCD_VERSION="${PROJECT_VERSION}")

# The package's Python files, copied beside the extension whenever they change.
set(mgcd_python_files __init__.py _mgcd.pyi _scenario_dict.py py.typed series.py)
set(mgcd_python_copies)
foreach(f IN LISTS mgcd_python_files)
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/mgcd/${f}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/mgcd/${f}
            ${CMAKE_CURRENT_BINARY_DIR}/mgcd/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mgcd/${f}
    COMMENT "mgcd Python package: ${f}")
  list(APPEND mgcd_python_copies ${CMAKE_CURRENT_BINARY_DIR}/mgcd/${f})
endforeach()
add_custom_target(mgcd_python_package ALL DEPENDS ${mgcd_python_copies})
add_dependencies(mgcd_python mgcd_python_package)

# Where `cmake --install` puts the package, relative to the prefix: the interpreter's own
# site-packages layout, so that `--prefix ~/.local` is found without PYTHONPATH (user site).
set(MGCD_PYTHON_INSTALL_DIR
  "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
  CACHE STRING "Install folder of the mgcd Python package (relative to the prefix, or absolute)")
install(TARGETS mgcd_python LIBRARY DESTINATION ${MGCD_PYTHON_INSTALL_DIR}/mgcd COMPONENT python)
list(TRANSFORM mgcd_python_files PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/mgcd/)
install(FILES ${mgcd_python_files} DESTINATION ${MGCD_PYTHON_INSTALL_DIR}/mgcd COMPONENT python)
