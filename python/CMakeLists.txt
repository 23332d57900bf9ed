# The Python package `stewart` (python/stewart): its pure-Python part copied and its native
# part (_stewart, pybind11 over the station's link code) built into
# ${CMAKE_BINARY_DIR}/python/stewart, so that `PYTHONPATH=build/host/python` imports the
# build's package (README). Debian's Python and pybind11 (toolchain/deps.sh).
set(Python3_EXECUTABLE /usr/bin/python3)
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

set(STEWART_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
# NO_EXTRAS: no link-time optimisation (a slow serial link step for a thin layer of calls).
pybind11_add_module(_stewart NO_EXTRAS src/stewart_module.cpp)
target_link_libraries(_stewart PRIVATE stewart_station stewart_record stewart_warnings)
set_target_properties(_stewart PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${STEWART_PYTHON_DIR}/stewart)

file(GLOB _stewart_py CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/stewart/*.py ${CMAKE_CURRENT_SOURCE_DIR}/stewart/*.pyi
     ${CMAKE_CURRENT_SOURCE_DIR}/stewart/py.typed)
set(_stewart_copied)
foreach(_f ${_stewart_py})
  get_filename_component(_n ${_f} NAME)
  add_custom_command(OUTPUT ${STEWART_PYTHON_DIR}/stewart/${_n} COMMAND ${CMAKE_COMMAND} -E copy_if_different ${_f}
                     ${STEWART_PYTHON_DIR}/stewart/${_n} DEPENDS ${_f})
  list(APPEND _stewart_copied ${STEWART_PYTHON_DIR}/stewart/${_n})
endforeach()
# The environment's domain randomisation draws from the default campaign's spreads (stewart/gym.py).
set(_campaign_spec ${PROJECT_SOURCE_DIR}/tools/campaign/specs/default.toml)
add_custom_command(OUTPUT ${STEWART_PYTHON_DIR}/stewart/campaign_default.toml
                   COMMAND ${CMAKE_COMMAND} -E copy_if_different ${_campaign_spec} ${STEWART_PYTHON_DIR}/stewart/campaign_default.toml
                   DEPENDS ${_campaign_spec})
list(APPEND _stewart_copied ${STEWART_PYTHON_DIR}/stewart/campaign_default.toml)
add_custom_target(stewart_python ALL DEPENDS ${_stewart_copied} _stewart)

# The stepped simulation (stewart._sim, sil/sil_session.hpp): only where the simulator is
# built (not the operator's side alone).
if(TARGET stewart_sil)
  pybind11_add_module(_sim NO_EXTRAS src/sim_module.cpp)
  target_link_libraries(_sim PRIVATE stewart_sil stewart_warnings)
  set_target_properties(_sim PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${STEWART_PYTHON_DIR}/stewart)
  add_dependencies(stewart_python _sim)
endif()
