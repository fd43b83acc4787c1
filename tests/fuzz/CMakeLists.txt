# libFuzzer targets, one executable per reader: fuzz_<name>, built by `cmake --preset fuzz`.
# Seeds live in tests/fuzz/corpus/<name>/; tests/fuzz/run.sh runs each target for a bounded time.
set(FURROW_FUZZ_TARGETS pcd ply kitti cloud yolo calibration workspace preset extrinsic image_corners)
add_library(furrow_fuzz_entries STATIC ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_entries.cpp)
target_include_directories(furrow_fuzz_entries PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(furrow_fuzz_entries PUBLIC furrow_core PRIVATE furrow_warnings)
foreach(name ${FURROW_FUZZ_TARGETS})
  set(src ${CMAKE_CURRENT_BINARY_DIR}/fuzz_${name}.cpp)
  file(WRITE ${src}.in
    "// Generated: libFuzzer entry for the '${name}' reader.\n"
    "#include \"tests/fuzz/fuzz_entries.h\"\n"
    "extern \"C\" int LLVMFuzzerTestOneInput(const std::uint8_t* d, std::size_t n) {\n"
    "  furrow::fuzz::run(\"${name}\", d, n);\n  return 0;\n}\n")
  configure_file(${src}.in ${src} COPYONLY)
  add_executable(fuzz_${name} ${src})
  target_link_libraries(fuzz_${name} PRIVATE furrow_fuzz_entries)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
