find_package(GTest REQUIRED)
include(GoogleTest)

# hush_test(NAME SOURCES file... LIBS library... [CLI] [GROUP label filter]...)
# One test program, linked with the libraries it tests only (planning tests
# also link hush_abstraction: tests/fixture.h loads the shipped worlds through
# it). CLI: the program runs the `hush` binary, which is built first. Each
# GROUP registers the tests matching a gtest filter under a ctest label, so the
# quick run (`ctest -LE "scale|ipopt"`) can leave them out; the other tests of
# the program carry the label `quick`. Tests keep no slip calibrations between
# runs (HUSH_CACHE_DIR=off): each test calibrates what it needs.
function(hush_test name)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "CLI" "" "SOURCES;LIBS;GROUP")
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE HUSH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(ARG_CLI)
    target_compile_definitions(${name} PRIVATE HUSH_BINARY="$<TARGET_FILE:hush>")
    add_dependencies(${name} hush)
  endif()
  set(grouped "")
  while(ARG_GROUP)
    list(POP_FRONT ARG_GROUP label filter)
    gtest_discover_tests(${name} TEST_FILTER "${filter}" DISCOVERY_TIMEOUT 60
                         PROPERTIES TIMEOUT 1800 LABELS ${label} ENVIRONMENT HUSH_CACHE_DIR=off)
    list(APPEND grouped ${filter})
  endwhile()
  set(rest "*")
  if(grouped)
    list(JOIN grouped ":" excluded)
    set(rest "-${excluded}")
  endif()
  gtest_discover_tests(${name} TEST_FILTER "${rest}" DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 1200 LABELS quick ENVIRONMENT HUSH_CACHE_DIR=off)
endfunction()

set(planning hush_abstraction)  # hush_planning, and the fixture's world loading

hush_test(random_test SOURCES base/random_test.cpp LIBS hush_base)
hush_test(parallel_test SOURCES base/parallel_test.cpp LIBS hush_base)
hush_test(line_writer_test SOURCES base/line_writer_test.cpp LIBS hush_base)
# Reads the sources, links nothing of hush: the include graph stands in layers.
hush_test(include_graph_test SOURCES base/include_graph_test.cpp)

hush_test(fast_math_test SOURCES planning/internal/fast_math_test.cpp LIBS ${planning})
hush_test(transient_chain_test SOURCES planning/internal/transient_chain_test.cpp LIBS ${planning})
hush_test(gridworld_test SOURCES planning/gridworld_test.cpp LIBS ${planning})
hush_test(reach_avoid_test SOURCES planning/reach_avoid_test.cpp LIBS ${planning})
hush_test(swap_collision_test SOURCES planning/swap_collision_test.cpp LIBS ${planning})
hush_test(occupancy_test SOURCES planning/occupancy_test.cpp LIBS ${planning})
hush_test(policy_test SOURCES planning/policy_test.cpp LIBS ${planning})
hush_test(game_fingerprint_test SOURCES planning/game_fingerprint_test.cpp LIBS ${planning})
hush_test(baseline_test SOURCES planning/baseline_test.cpp LIBS ${planning})
hush_test(bounds_test SOURCES planning/bounds_test.cpp LIBS ${planning})
hush_test(imaginary_play_test SOURCES planning/imaginary_play_test.cpp LIBS ${planning})
hush_test(execution_test SOURCES planning/execution_test.cpp LIBS ${planning})
hush_test(evaluation_test SOURCES planning/evaluation_test.cpp LIBS ${planning})
hush_test(ccp_test SOURCES planning/ccp_test.cpp LIBS ${planning}
          GROUP scale "ScaleWorlds/*" ipopt "TwoAgentWorlds/SolversAgreeOnWorld.*")
hush_test(multistart_test SOURCES planning/multistart_test.cpp LIBS ${planning})
hush_test(streamed_ccp_test SOURCES planning/streamed_ccp_test.cpp LIBS ${planning})
hush_test(constrained_test SOURCES planning/constrained_test.cpp LIBS ${planning})

hush_test(world_file_test SOURCES sim/world_file_test.cpp LIBS hush_sim)
hush_test(world_file_continuous_test SOURCES sim/world_file_continuous_test.cpp LIBS hush_sim)
hush_test(setting_text_test SOURCES sim/setting_text_test.cpp LIBS hush_sim)
hush_test(link_model_test SOURCES sim/link_model_test.cpp LIBS hush_sim)
hush_test(world_file_errors_test SOURCES sim/world_file_errors_test.cpp LIBS hush_abstraction)
hush_test(geometry_test SOURCES sim/geometry_test.cpp LIBS hush_sim)
hush_test(physics_world_test SOURCES sim/physics_world_test.cpp LIBS hush_sim)
hush_test(waypoint_controller_test SOURCES sim/waypoint_controller_test.cpp LIBS hush_sim)
hush_test(line_of_sight_test SOURCES sim/line_of_sight_test.cpp LIBS hush_sim)
hush_test(episode_record_test SOURCES sim/episode_record_test.cpp LIBS hush_sim)

hush_test(grid_abstraction_test SOURCES abstraction/grid_abstraction_test.cpp
          LIBS hush_abstraction)
hush_test(grid_link_test SOURCES abstraction/grid_link_test.cpp LIBS hush_abstraction hush_sim)

hush_test(cell_grid_test SOURCES abstraction/cell_grid_test.cpp LIBS hush_abstraction hush_sim)
hush_test(cell_classification_test SOURCES abstraction/cell_classification_test.cpp
          LIBS hush_abstraction hush_sim)
hush_test(slip_calibration_test SOURCES abstraction/slip_calibration_test.cpp
          LIBS hush_abstraction hush_sim)
hush_test(closed_loop_test SOURCES abstraction/closed_loop_test.cpp LIBS hush_abstraction hush_sim)
hush_test(closed_loop_episode_run_test SOURCES abstraction/closed_loop_episode_run_test.cpp
          LIBS hush_abstraction hush_sim)
hush_test(physics_warnings_test SOURCES abstraction/physics_warnings_test.cpp
          LIBS hush_abstraction hush_sim)
hush_test(physics_slip_test SOURCES abstraction/physics_slip_test.cpp LIBS hush_abstraction hush_sim)
hush_test(calibration_cache_test SOURCES abstraction/calibration_cache_test.cpp
          LIBS hush_abstraction hush_sim)

hush_test(offscreen_context_test SOURCES render/offscreen_context_test.cpp LIBS hush_render)
hush_test(text_test SOURCES render/text_test.cpp LIBS hush_render)
hush_test(scene_test SOURCES render/scene_test.cpp LIBS hush_render)
# The video test reads its MP4s back with FFmpeg's demuxer and decoder.
pkg_check_modules(FFMPEG_DECODE REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil libswscale)
hush_test(video_test SOURCES render/video_test.cpp LIBS hush_render PkgConfig::FFMPEG_DECODE)
hush_test(heatmap_test SOURCES render/heatmap_test.cpp LIBS hush_render)
hush_test(plot_test SOURCES render/plot_test.cpp LIBS hush_render)
hush_test(output_file_test SOURCES render/output_file_test.cpp LIBS hush_render)

hush_test(synthesize_test SOURCES study/synthesize_test.cpp LIBS hush_study CLI
          GROUP ipopt "Synthesize.Ipopt*")
hush_test(tradeoff_test SOURCES study/tradeoff_test.cpp LIBS hush_study CLI)
hush_test(output_directory_test SOURCES study/output_directory_test.cpp LIBS hush_study CLI)
hush_test(output_lock_fallback_test SOURCES study/output_lock_fallback_test.cpp LIBS hush_study spdlog::spdlog)
hush_test(sweep_file_test SOURCES study/sweep_file_test.cpp LIBS hush_study)
hush_test(command_line_test SOURCES app/command_line_test.cpp LIBS hush_app CLI)
hush_test(errors_test SOURCES app/errors_test.cpp LIBS hush_app)
hush_test(abstract_test SOURCES app/abstract_test.cpp LIBS hush_app CLI)
hush_test(evaluate_test SOURCES app/evaluate_test.cpp LIBS hush_app CLI)
hush_test(run_test SOURCES app/run_test.cpp LIBS hush_app CLI)
hush_test(sweep_test SOURCES app/sweep_test.cpp LIBS hush_app CLI)

if(HUSH_HAVE_LIBFUZZER)
  add_subdirectory(fuzz)
endif()

hush_test(expectation_test SOURCES api/expectation_test.cpp LIBS hush_api)
hush_test(combine_test SOURCES api/combine_test.cpp LIBS hush_api)
hush_test(policies_progress_test SOURCES api/policies_progress_test.cpp LIBS hush_api)
hush_test(collision_statistics_test SOURCES api/collision_statistics_test.cpp LIBS hush_api
          GROUP physics "PaperTwoAgent.*")

hush_test(work_queue_test SOURCES cluster/work_queue_test.cpp LIBS hush_cluster)
# The MPI ranks for real, when MPI was found: mpirun -n 2 on this machine.
if(HUSH_HAVE_MPI)
  add_executable(mpi_ranks cluster/mpi_ranks.cpp)
  target_link_libraries(mpi_ranks PRIVATE hush_cluster hush_api)
  add_dependencies(mpi_ranks hush_mpi)
  set_target_properties(mpi_ranks PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/app)
  add_test(NAME MpiRanks.TwoRanksShareTheTasks
           COMMAND ${MPIEXEC_EXECUTABLE} ${HUSH_MPIEXEC_FLAGS} -n 2 $<TARGET_FILE:mpi_ranks> 2)
  set_tests_properties(MpiRanks.TwoRanksShareTheTasks PROPERTIES LABELS "quick;mpi" TIMEOUT 120
                       ENVIRONMENT "${HUSH_MPI_ENVIRONMENT}")
  target_compile_definitions(sweep_test PRIVATE HUSH_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()

# docs/api.md shows tests/consumer/ verbatim and every metric.
hush_test(api_doc_test SOURCES docs/api_doc_test.cpp LIBS hush_api)

# The Python module (python/, docs/python.md): pytest under the interpreter
# it was built for, one ctest per test file, on the module in build/python.
if(HUSH_PYTHON)
  file(GLOB python_tests RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/python
       ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(file IN LISTS python_tests)
    string(REGEX REPLACE "^test_(.*)\\.py$" "\\1" name ${file})
    add_test(NAME python.${name}
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/python/${file}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(python.${name} PROPERTIES LABELS quick TIMEOUT 1200 ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python;HUSH_CACHE_DIR=off;HUSH_SOURCE_DIR=${PROJECT_SOURCE_DIR};HUSH_BINARY=$<TARGET_FILE:hush>")
  endforeach()
endif()

# The installed package (cmake/HushInstall.cmake) as a user builds against it:
# tests/package_test.cmake installs this build tree into a fresh prefix and
# builds and runs tests/consumer/ there. Not in sanitizer or fuzzer builds,
# whose libraries need their instrumentation flags in the consumer's link.
if(NOT HUSH_SANITIZE AND NOT HUSH_FUZZ)
  add_test(NAME package.InstallBuildAndRunTheConsumer
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                   -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_test
                   "-DGENERATOR=${CMAKE_GENERATOR}" -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
                   -DCXX_COMPILER=${CMAKE_CXX_COMPILER} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
                   "-DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}"
                   "-DPYTHON=$<$<BOOL:${HUSH_PYTHON}>:${Python_EXECUTABLE}>"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/package_test.cmake)
  set_tests_properties(package.InstallBuildAndRunTheConsumer PROPERTIES LABELS package TIMEOUT 1200)
endif()
