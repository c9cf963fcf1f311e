find_package(GTest REQUIRED)
include(GoogleTest)

# Fast unit tests run under the sanitizers too; `slow` ones (paper
# reproduction, Ipopt CCP, end-to-end) only in the normal build.
function(hush_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE hush_app GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE HUSH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             HUSH_BINARY="$<TARGET_FILE:hush>")
  add_dependencies(${name} hush)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 1200)
endfunction()

hush_test(fast_math_test planning/internal/fast_math_test.cpp)
hush_test(parallel_test planning/internal/parallel_test.cpp)
hush_test(gridworld_test planning/gridworld_test.cpp)
hush_test(reach_avoid_test planning/reach_avoid_test.cpp)
hush_test(occupancy_test planning/occupancy_test.cpp)
hush_test(baseline_test planning/baseline_test.cpp)
hush_test(bounds_test planning/bounds_test.cpp)
hush_test(execution_test planning/execution_test.cpp)
hush_test(ccp_test planning/ccp_test.cpp)
hush_test(multistart_test planning/multistart_test.cpp)
hush_test(constrained_test planning/constrained_test.cpp)
hush_test(world_spec_test sim/world_spec_test.cpp)
hush_test(synthesize_test app/synthesize_test.cpp)
hush_test(tradeoff_test app/tradeoff_test.cpp)

add_executable(random_test base/random_test.cpp)
target_link_libraries(random_test PRIVATE hush_base GTest::gtest_main)
gtest_discover_tests(random_test)

# Unit tests of one library alone: `hush_unit_test(name LIB sources...)` links
# only LIB and GTest (no hush_app), so a module is tested without the others.
function(hush_unit_test name lib)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ${lib} GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

hush_unit_test(geometry_test hush_sim sim/geometry_test.cpp)
hush_unit_test(physics_world_test hush_sim sim/physics_world_test.cpp)
hush_unit_test(waypoint_controller_test hush_sim sim/waypoint_controller_test.cpp)
hush_unit_test(line_of_sight_test hush_sim sim/line_of_sight_test.cpp)
hush_unit_test(episode_record_test hush_sim sim/episode_record_test.cpp)
