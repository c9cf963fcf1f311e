# The Python module `hush` (docs/python.md): the package python/hush/ (pure
# Python: __init__.py, the PettingZoo-shaped environment's spaces) over the
# compiled extension hush._hush (pybind11, bindings.cpp and env.cpp), built
# for Debian's /usr/bin/python3, which has numpy and pytest (a pyenv
# python3 earlier on PATH would lack them); -DPython_EXECUTABLE=... picks another.
if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

pybind11_add_module(hush_python MODULE NO_EXTRAS module.cpp world.cpp policies.cpp env.cpp)
set_target_properties(hush_python PROPERTIES OUTPUT_NAME _hush
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/hush)
target_link_libraries(hush_python PRIVATE hush_app hush_study hush_api hush_render hush_abstraction
                      hush_planning hush_sim spdlog::spdlog nlohmann_json::nlohmann_json)
target_include_directories(hush_python PRIVATE ${PROJECT_SOURCE_DIR})

# The pure-Python files beside the extension, so build/python is importable
# (PYTHONPATH=build/python) as the installed package is.
set(HUSH_PYTHON_FILES __init__.py spaces.py)
foreach(file IN LISTS HUSH_PYTHON_FILES)
  configure_file(hush/${file} ${CMAKE_CURRENT_BINARY_DIR}/hush/${file} COPYONLY)
endforeach()

# Installed as <prefix>/lib/python3/dist-packages/hush, Debian's layout for
# its python3 (PYTHONPATH=<prefix>/lib/python3/dist-packages).
set(HUSH_PYTHON_INSTALL_DIR lib/python3/dist-packages/hush)
install(TARGETS hush_python LIBRARY DESTINATION ${HUSH_PYTHON_INSTALL_DIR})
list(TRANSFORM HUSH_PYTHON_FILES PREPEND hush/)
install(FILES ${HUSH_PYTHON_FILES} DESTINATION ${HUSH_PYTHON_INSTALL_DIR})

set(HUSH_PYTHON_BUILD_DIR ${CMAKE_CURRENT_BINARY_DIR} PARENT_SCOPE)
