# The libFuzzer target over the readers and the command-line parser (clang only; scripts/fuzz.sh).
include(${PROJECT_SOURCE_DIR}/examples/dirfield/sources.cmake)
add_executable(fuzz_inputs fuzz_inputs.cpp ${DIRFIELD_CLI_SOURCES})
target_include_directories(fuzz_inputs PRIVATE ${PROJECT_SOURCE_DIR}/examples/dirfield)
target_compile_options(fuzz_inputs PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
target_link_options(fuzz_inputs PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_inputs PRIVATE dirfield_programs)
set_target_properties(fuzz_inputs PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)
