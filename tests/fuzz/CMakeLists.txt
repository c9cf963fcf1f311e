# libFuzzer harnesses (HUSH_FUZZ=ON with clang). Run, e.g.:
#   cp worlds/*.yaml CORPUS/ && world_file_fuzz -dict=tests/fuzz/world_file.dict CORPUS
add_executable(world_file_fuzz world_file_fuzz.cpp)
target_include_directories(world_file_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(world_file_fuzz PRIVATE hush_abstraction nlohmann_json::nlohmann_json)
target_link_options(world_file_fuzz PRIVATE -fsanitize=fuzzer)
