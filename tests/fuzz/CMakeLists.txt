# libFuzzer harnesses (HUSH_FUZZ=ON with clang). Run, e.g.:
#   cp worlds/*.yaml CORPUS/ && world_file_fuzz -dict=tests/fuzz/world_file.dict CORPUS
add_executable(world_file_fuzz world_file_fuzz.cpp)
target_include_directories(world_file_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(world_file_fuzz PRIVATE hush_abstraction nlohmann_json::nlohmann_json)
target_link_options(world_file_fuzz PRIVATE -fsanitize=fuzzer)

# Sweep files: cp sweeps/*.yaml CORPUS/ && sweep_file_fuzz -dict=tests/fuzz/sweep_file.dict CORPUS
# The parser's source alone, not all of hush_study (render, ...).
add_executable(sweep_file_fuzz sweep_file_fuzz.cpp ${PROJECT_SOURCE_DIR}/study/sweep_file.cpp
  ${PROJECT_SOURCE_DIR}/study/version.cpp)
target_include_directories(sweep_file_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(sweep_file_fuzz PRIVATE HUSH_VERSION="${PROJECT_VERSION}"
  HUSH_COMMIT="commit ${HUSH_COMMIT}")
target_link_libraries(sweep_file_fuzz PRIVATE hush_api)
target_link_options(sweep_file_fuzz PRIVATE -fsanitize=fuzzer)
