# The Python module `trayseg` (pybind11, numpy): build/app/python/trayseg.*.so,
# importable with PYTHONPATH=build/app/python; `cmake --install build
# --component python` copies it into TRAYSEG_PYTHON_INSTALL_DIR.
# The module is a shared object, so the static libraries it links are
# compiled as position-independent code; -fno-semantic-interposition keeps
# the inlining of the executable's default PIE build (no other change to the
# code, and none to the bits: -ffp-contract=off still holds).
set_target_properties(trayseg_physics trayseg_render trayseg_app PROPERTIES POSITION_INDEPENDENT_CODE ON)
foreach(lib trayseg_physics trayseg_render trayseg_app)
  target_compile_options(${lib} PRIVATE -fno-semantic-interposition)
endforeach()

pybind11_add_module(trayseg_python NO_EXTRAS  # no LTO or stripping: the physics is in the static libraries
  module.cpp
  py_analysis.cpp
  py_bind_simulation.cpp
  py_simulation.cpp
  py_state.cpp
  session.cpp
)
target_link_libraries(trayseg_python PRIVATE trayseg_app)
set_target_properties(trayseg_python PROPERTIES
  OUTPUT_NAME trayseg
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# Where pip would put it for this interpreter (sysconfig's platlib: on
# Debian /usr/local/lib/python3.X/dist-packages), relative to the install
# prefix when it lies under it (so that --prefix moves it).
if(NOT DEFINED TRAYSEG_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                  OUTPUT_VARIABLE site OUTPUT_STRIP_TRAILING_WHITESPACE)
  cmake_path(IS_PREFIX CMAKE_INSTALL_PREFIX "${site}" NORMALIZE under_prefix)
  if(under_prefix)
    cmake_path(RELATIVE_PATH site BASE_DIRECTORY "${CMAKE_INSTALL_PREFIX}")
  endif()
  set(TRAYSEG_PYTHON_INSTALL_DIR "${site}" CACHE PATH
      "where cmake --install puts the trayseg Python module (relative: under CMAKE_INSTALL_PREFIX)")
endif()
install(TARGETS trayseg_python LIBRARY DESTINATION "${TRAYSEG_PYTHON_INSTALL_DIR}" COMPONENT python)
