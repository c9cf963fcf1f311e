add_library(hush_api policies.cpp evaluate.cpp expectation.cpp)
target_include_directories(hush_api PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(hush_api PUBLIC hush_abstraction hush_planning hush_sim
                      PRIVATE spdlog::spdlog)
