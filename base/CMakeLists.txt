# hush_base: header-only foundations below every other module (random streams, FNV-1a).
add_library(hush_base INTERFACE)
target_include_directories(hush_base INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
