# hush_base: the foundations below every other module (random streams, FNV-1a,
# ParallelFor and its thread pool).
add_library(hush_base parallel.cpp)
target_include_directories(hush_base PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
# Threads is PUBLIC: ParallelFor, a template in base/parallel.h, starts
# std::threads in its callers.
target_link_libraries(hush_base PUBLIC Threads::Threads)
