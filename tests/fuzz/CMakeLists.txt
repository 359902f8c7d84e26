# libFuzzer targets for the parsers (RRBENCH_FUZZ=ON, clang only). Each target writes its input
# to a file and reads it with the parser: an InputError is the expected outcome of bad input;
# any other exception, a crash or a sanitizer finding is a bug. Seed corpora in corpus/<target>/.
foreach(target results_csv results_jsonl)
  add_executable(rrbench_fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(rrbench_fuzz_${target} PRIVATE rrbench::dataset_bop rrbench_build_options)
  target_link_options(rrbench_fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
