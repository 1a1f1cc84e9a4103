# libFuzzer targets (clang only), with the library built under ASan and UBSan: -DPMTOK_FUZZ=ON.
# scripts/fuzz.sh builds and runs them.
foreach(target mesh_reader encode token_file decoder)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_compile_options(fuzz_${target} PRIVATE ${PMTOK_WARNINGS})
  target_link_libraries(fuzz_${target} PRIVATE pmtok::pmtok)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
