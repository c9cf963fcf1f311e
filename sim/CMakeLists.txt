add_library(hush_sim world_spec.cpp)
target_include_directories(hush_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hush_sim PUBLIC hush_base PRIVATE yaml-cpp)
