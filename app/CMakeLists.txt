add_library(hush_app abstract.cpp synthesize.cpp evaluate.cpp progress.cpp run.cpp run_page.cpp record_file.cpp tradeoff.cpp settings.cpp report.cpp summary.cpp errors.cpp
  output_directory.cpp prism_export.cpp sweep_file.cpp sweep_job.cpp sweep.cpp)
target_include_directories(hush_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hush_app PUBLIC hush_api hush_render hush_cluster hush_abstraction hush_planning hush_sim
                      PRIVATE nlohmann_json::nlohmann_json spdlog::spdlog)
# HUSH_COMMIT: the source commit (top-level CMakeLists.txt).
target_compile_definitions(hush_app PRIVATE HUSH_VERSION="${PROJECT_VERSION}"
                           HUSH_COMMIT="commit ${HUSH_COMMIT}")

add_executable(hush main.cpp)
if(TARGET hush_mpi)
  add_dependencies(hush hush_mpi)  # mpirun -n N hush ... loads it from beside the binary
endif()
target_link_libraries(hush PRIVATE hush_app CLI11::CLI11 spdlog::spdlog)
