# The hush command line: argument wiring, exit codes, progress bars on
# stderr; the work is hush_study's.
add_library(hush_app errors.cpp progress.cpp overrides.cpp)
target_include_directories(hush_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hush_app PUBLIC hush_study PRIVATE spdlog::spdlog)

add_executable(hush main.cpp)
if(TARGET hush_mpi)
  add_dependencies(hush hush_mpi)  # mpirun -n N hush ... loads it from beside the binary
endif()
target_link_libraries(hush PRIVATE hush_app CLI11::CLI11 spdlog::spdlog)
