# The Python module `steadyhand` (pybind11, Debian's python3): a package folder
# build/<preset>/python/steadyhand/ holding the compiled _steadyhand extension, __init__.py and the
# .pyi stub. Not built with the sanitizer preset (an ASan module cannot be imported into an
# uninstrumented interpreter).
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
find_package(pybind11 CONFIG REQUIRED)
# The Python the module is built for, major.minor (the .deb depends on it: cmake/Packaging.cmake).
set(STEADYHAND_PYTHON_VERSION ${Python_VERSION_MAJOR}.${Python_VERSION_MINOR} CACHE INTERNAL "")

set(STEADYHAND_PYTHON_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "")
file(GLOB py_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(steadyhand_python MODULE NO_EXTRAS ${py_srcs})
set_target_properties(steadyhand_python PROPERTIES OUTPUT_NAME _steadyhand
  LIBRARY_OUTPUT_DIRECTORY ${STEADYHAND_PYTHON_DIR}/steadyhand)
# The module sits on top of the libraries: recordings, participants (devices) and the study runner.
target_link_libraries(steadyhand_python PRIVATE steadyhand::replays steadyhand::devices steadyhand::study steadyhand::sweep steadyhand_flags)

# The pure-Python part, copied beside the extension whenever it changes.
set(py_files __init__.py _steadyhand.pyi analysis.py py.typed results.py sweeps.py)
set(py_outputs "")
foreach(f ${py_files})
  add_custom_command(OUTPUT ${STEADYHAND_PYTHON_DIR}/steadyhand/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/steadyhand/${f} ${STEADYHAND_PYTHON_DIR}/steadyhand/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/steadyhand/${f})
  list(APPEND py_outputs ${STEADYHAND_PYTHON_DIR}/steadyhand/${f})
endforeach()
add_custom_target(steadyhand_python_files ALL DEPENDS ${py_outputs})
add_dependencies(steadyhand_python steadyhand_python_files)

# cmake --install: under the prefix, where Debian's python3 looks with --prefix /usr
# (/usr/lib/python3/dist-packages), unless STEADYHAND_PYTHON_INSTALL_DIR says otherwise.
set(STEADYHAND_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE PATH
  "Where cmake --install puts the steadyhand Python package (relative: under the prefix)")
install(TARGETS steadyhand_python LIBRARY DESTINATION ${STEADYHAND_PYTHON_INSTALL_DIR}/steadyhand COMPONENT python)
foreach(f ${py_files})
  install(FILES steadyhand/${f} DESTINATION ${STEADYHAND_PYTHON_INSTALL_DIR}/steadyhand COMPONENT python)
endforeach()
