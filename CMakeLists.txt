cmake_minimum_required(VERSION 3.22)
project(hush VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(HUSH_WERROR "Treat warnings as errors" OFF)
option(HUSH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HUSH_BUILD_BENCH "Build the benchmark programs in bench/" ON)
option(HUSH_FUZZ "Build the libFuzzer harnesses in tests/fuzz (needs clang)" OFF)
# Off by default in sanitizer and fuzzer builds: an instrumented extension
# cannot be loaded into an uninstrumented Python.
if(HUSH_SANITIZE OR HUSH_FUZZ)
  set(hush_python_default OFF)
else()
  set(hush_python_default ON)
endif()
option(HUSH_PYTHON "Build the Python module hush (python/, pybind11)" ${hush_python_default})
if(HUSH_PYTHON)
  # The static libraries are linked into the Python extension, a shared object.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
if(HUSH_WERROR)
  add_compile_options(-Werror)
endif()
if(HUSH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(HUSH_FUZZ)
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_FLAGS -fsanitize=fuzzer)
  check_cxx_source_compiles([[
    #include <cstddef>
    #include <cstdint>
    extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }
  ]] HUSH_HAVE_LIBFUZZER)
  unset(CMAKE_REQUIRED_FLAGS)
  if(HUSH_HAVE_LIBFUZZER)
    add_compile_options(-fsanitize=fuzzer-no-link)  # coverage of the libraries fuzzed
  else()
    message(WARNING "HUSH_FUZZ: ${CMAKE_CXX_COMPILER} has no -fsanitize=fuzzer (use CXX=clang++)")
  endif()
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)
find_package(box2d REQUIRED)

# The source commit, read when CMake configures (scripts/build.sh configures on
# every build); "unknown" outside a git checkout. The version text of `hush
# --version` and part of the slip calibration cache's keys.
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} describe --always --dirty --abbrev=12
                OUTPUT_VARIABLE HUSH_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT HUSH_COMMIT)
  set(HUSH_COMMIT "unknown")
endif()

add_subdirectory(base)
add_subdirectory(cluster)
add_subdirectory(planning)
add_subdirectory(sim)
add_subdirectory(abstraction)
add_subdirectory(api)
add_subdirectory(render)
add_subdirectory(study)
add_subdirectory(app)
if(HUSH_PYTHON)
  add_subdirectory(python)
endif()
# cmake --install: the libraries, headers, package config, hush and the worlds
include(cmake/HushInstall.cmake)

enable_testing()
add_subdirectory(tests)
if(HUSH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
