add_library(hush_planning
  markov_game.cpp
  memory_estimate.cpp
  gridworld.cpp
  reach_avoid.cpp
  transition_kernel.cpp
  policy.cpp
  game_fingerprint.cpp
  occupancy.cpp
  transient_program.cpp
  action_classes.cpp
  soft_bellman.cpp
  ipopt_program.cpp
  baseline.cpp
  ccp.cpp
  samplers.cpp
  imaginary_play.cpp
  execution.cpp
  evaluation.cpp
  synthesis.cpp
  multistart.cpp
  constrained.cpp
  internal/transient_chain.cpp
  internal/streamed_ccp.cpp
)
target_include_directories(hush_planning PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
# Lets min/max and selects in the numeric kernels vectorize; hush never reads
# floating-point exception flags. (Not -ffast-math: results stay IEEE exact.)
target_compile_options(hush_planning PRIVATE -fno-trapping-math)
# Eigen is PUBLIC: internal headers used by tests expose Eigen sparse types.
target_link_libraries(hush_planning PUBLIC Eigen3::Eigen hush_base PRIVATE PkgConfig::IPOPT)
