add_library(hush_app abstract.cpp synthesize.cpp evaluate.cpp progress.cpp tradeoff.cpp settings.cpp report.cpp summary.cpp errors.cpp
  output_directory.cpp prism_export.cpp)
target_include_directories(hush_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hush_app PUBLIC hush_api hush_abstraction hush_planning hush_sim
                      PRIVATE nlohmann_json::nlohmann_json spdlog::spdlog)
target_compile_definitions(hush_app PRIVATE HUSH_VERSION="${PROJECT_VERSION}")

add_executable(hush main.cpp)
target_link_libraries(hush PRIVATE hush_app CLI11::CLI11 spdlog::spdlog)
