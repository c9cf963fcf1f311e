add_library(hush_sim world_spec.cpp setting_text.cpp)
target_include_directories(hush_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hush_sim PRIVATE yaml-cpp)
