# hush_study: the studies a researcher runs on worlds, as a library: the main
# job (synthesis, the physics sweep, media, report.json, summary.md,
# index.html), evaluations with expectations, sweeps over MPI ranks, the
# tradeoff curve, the grid a world abstracts to, and the output directories
# they write. The hush command line (app/) and the Python module call it.
add_library(hush_study abstract.cpp synthesize.cpp evaluate.cpp run.cpp run_page.cpp record_file.cpp
  tradeoff.cpp settings.cpp report.cpp summary.cpp output_directory.cpp prism_export.cpp
  sweep_file.cpp sweep_job.cpp sweep_page.cpp sweep.cpp html.cpp version.cpp)
target_include_directories(hush_study PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(hush_study PUBLIC hush_api hush_render hush_cluster hush_abstraction hush_planning hush_sim
                      nlohmann_json::nlohmann_json PRIVATE spdlog::spdlog)
# HUSH_COMMIT: the source commit (top-level CMakeLists.txt).
target_compile_definitions(hush_study PRIVATE HUSH_VERSION="${PROJECT_VERSION}"
                           HUSH_COMMIT="commit ${HUSH_COMMIT}")
