# The installed package, tested as a user meets it (ctest label `package`):
# installs the build tree into a fresh prefix, builds tests/consumer/ against
# it with find_package(hush) and runs that program on the installed
# share/hush/worlds/paper_two_agent.yaml; also compiles every installed header
# through hush::hush alone and runs the installed `hush --version`.
#
#   cmake -DBUILD_DIR=... -DCONSUMER_DIR=... -DWORK_DIR=... -DGENERATOR=...
#         -DMAKE_PROGRAM=... -DCXX_COMPILER=... -DBUILD_TYPE=... [-DLAUNCHER=...]
#         [-DPYTHON=...] -P tests/package_test.cmake
#
# With PYTHON (a build with the Python module), that interpreter imports
# hush from the prefix's lib/python3/dist-packages and evaluates the
# installed world, as docs/python.md tells users to.
#
# WORK_DIR is removed and made again. The consumer builds with the build's
# generator, compiler and compiler launcher, and with warnings as errors.
cmake_minimum_required(VERSION 3.22)

foreach(input BUILD_DIR CONSUMER_DIR WORK_DIR GENERATOR MAKE_PROGRAM CXX_COMPILER BUILD_TYPE)
  if(NOT ${input})
    message(FATAL_ERROR "package test: -D${input}=... missing")
  endif()
endforeach()

# Runs a command; on failure prints its output and stops the test.
function(run description)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE output
                  ERROR_VARIABLE output)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "package test: ${description} failed (${status}):\n${output}")
  endif()
  message(STATUS "${description}: ok")
endfunction()

set(prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
unset(ENV{DESTDIR})  # would move the installation away from the prefix

run("install into ${prefix}" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})

# Everything a user is told about (docs/api.md, README.md) is where it is said to be.
file(GLOB_RECURSE config ${prefix}/*/hushConfig.cmake)
file(GLOB_RECURSE config_version ${prefix}/*/hushConfigVersion.cmake)
set(world ${prefix}/share/hush/worlds/paper_two_agent.yaml)
foreach(file ${prefix}/bin/hush ${prefix}/include/hush/api/hush.h ${world})
  if(NOT EXISTS ${file})
    message(FATAL_ERROR "package test: ${file} not installed")
  endif()
endforeach()
if(NOT config OR NOT config_version)
  message(FATAL_ERROR "package test: no hushConfig.cmake and hushConfigVersion.cmake in ${prefix}")
endif()
message(STATUS "package config: ${config}")
run("installed hush --version" ${prefix}/bin/hush --version)

set(configure_options -G ${GENERATOR} -DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM}
    -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_BUILD_TYPE=${BUILD_TYPE}
    "-DCMAKE_CXX_FLAGS=-Wall -Wextra -Wpedantic -Werror" -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
if(LAUNCHER)
  list(APPEND configure_options "-DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER}")
endif()

# Configures and builds a project against the prefix; checks that it found
# hush in the prefix, not anywhere else.
function(build_against_prefix name source_dir)
  set(binary_dir ${WORK_DIR}/${name})
  run("configure ${name}" ${CMAKE_COMMAND} -S ${source_dir} -B ${binary_dir} ${configure_options})
  file(STRINGS ${binary_dir}/CMakeCache.txt hush_dir REGEX "^hush_DIR:")
  string(REGEX REPLACE "^hush_DIR:[A-Z]+=" "" hush_dir "${hush_dir}")
  cmake_path(IS_PREFIX prefix "${hush_dir}" NORMALIZE in_prefix)
  if(NOT in_prefix)
    message(FATAL_ERROR "package test: ${name} found hush at '${hush_dir}', not in ${prefix}")
  endif()
  run("build ${name}" ${CMAKE_COMMAND} --build ${binary_dir})
endfunction()

# Every installed header in one translation unit, compiled with hush::hush's
# include directories only: a header that includes one not installed fails.
# Not as system headers (NO_SYSTEM_FROM_IMPORTED), so warnings in them fail too.
file(GLOB_RECURSE headers RELATIVE ${prefix}/include/hush ${prefix}/include/hush/*.h)
list(LENGTH headers header_count)
set(headers_dir ${WORK_DIR}/headers-source)
set(includes "")
foreach(header IN LISTS headers)
  string(APPEND includes "#include \"${header}\"\n")
endforeach()
file(WRITE ${headers_dir}/all_headers.cpp "${includes}")
file(WRITE ${headers_dir}/CMakeLists.txt [[
cmake_minimum_required(VERSION 3.22)
project(all_headers LANGUAGES CXX)
find_package(hush 0.1 REQUIRED)
add_library(all_headers OBJECT all_headers.cpp)
target_link_libraries(all_headers PRIVATE hush::hush)
set_target_properties(all_headers PROPERTIES NO_SYSTEM_FROM_IMPORTED ON)
# OpenCV's own headers (render/ includes them) stay system headers: GCC
# drops an -I of a directory that is also -isystem.
target_include_directories(all_headers SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
]])
build_against_prefix(headers ${headers_dir})
message(STATUS "${header_count} installed headers compile through hush::hush")

# The user's program, built from tests/consumer/ as docs/api.md shows it.
build_against_prefix(consumer ${CONSUMER_DIR})
set(program ${WORK_DIR}/consumer/collision_check)
execute_process(COMMAND ${program} ${world} RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "package test: collision_check ${world} exited ${status}, not 0")
endif()
# An expectation that 300 episodes cannot show (no interval of them reaches
# below 0.001) fails, and the program says so with exit code 1.
execute_process(COMMAND ${program} ${world} "collision_rate<=0.001" RESULT_VARIABLE status)
if(NOT status EQUAL 1)
  message(FATAL_ERROR "package test: collision_check with an unmet expectation exited "
                      "${status}, not 1")
endif()

# The main job on the installed world and one rendered episode, through the
# installed hush::study and hush::render (tests/consumer/main_job.cpp).
set(job_out ${WORK_DIR}/main-job)
run("main_job ${world}" ${WORK_DIR}/consumer/main_job ${world} ${job_out})
foreach(file run/index.html run/report.json run/summary.md run/policy_min_dependency.csv
             episode.png episode.mp4)
  if(NOT EXISTS ${job_out}/${file})
    message(FATAL_ERROR "package test: main_job wrote no ${job_out}/${file}")
  endif()
endforeach()
file(GLOB videos ${job_out}/run/video_*.mp4)
if(NOT videos)
  message(FATAL_ERROR "package test: the main job through the package wrote no videos")
endif()
# The still is the frame size asked for: IHDR's width and height (bytes 16-23).
file(READ ${job_out}/episode.png ihdr OFFSET 16 LIMIT 8 HEX)
if(NOT ihdr STREQUAL "00000140000000b4")
  message(FATAL_ERROR "package test: episode.png is not 320 x 180 (IHDR ${ihdr})")
endif()
file(SIZE ${job_out}/episode.mp4 video_bytes)
if(video_bytes LESS 1000)
  message(FATAL_ERROR "package test: episode.mp4 has only ${video_bytes} bytes")
endif()
message(STATUS "the main job and a rendered episode through the package: ok")

# The Python module from the prefix, as docs/python.md says: PYTHONPATH is
# the prefix's lib/python3/dist-packages, and hush comes from there.
if(PYTHON)
  set(site ${prefix}/lib/python3/dist-packages)
  execute_process(
    COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${site} HUSH_CACHE_DIR=off ${PYTHON} -c
            "import hush, sys; assert hush.__file__.startswith(sys.argv[1]), hush.__file__; \
s = hush.evaluate(sys.argv[2], policy='baseline', comm='full', episodes=50); \
print(hush.__file__, s.success.physics.rate)"
            ${site} ${world}
    RESULT_VARIABLE status OUTPUT_VARIABLE output ERROR_VARIABLE output)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "package test: import hush from ${site} failed (${status}):\n${output}")
  endif()
  message(STATUS "installed Python module: ${output}")
endif()
