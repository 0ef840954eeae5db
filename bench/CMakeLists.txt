# Benchmarks: throughput figures, never run by the tests.
add_executable(bench_extract_cpu bench_extract_cpu.cpp)
target_link_libraries(bench_extract_cpu PRIVATE kpe_engine)

add_executable(bench_extract_vulkan bench_extract_vulkan.cpp)
target_link_libraries(bench_extract_vulkan PRIVATE kpe_host)

add_executable(bench_kp_writer bench_kp_writer.cpp)
target_link_libraries(bench_kp_writer PRIVATE kpe_host_hdf5 kpe_engine)

add_executable(bench_import_bvh bench_import_bvh.cpp)
target_link_libraries(bench_import_bvh PRIVATE kpe_import)
target_compile_definitions(bench_import_bvh PRIVATE KPE_SHARED_DIR="${KPE_SHARED_DIR}")
if(KPE_BUILD_TESTS)
  # One pass of each timing: the hand-computed check and the shared files parse.
  add_test(NAME bench.import_bvh COMMAND bench_import_bvh 1)
  set_tests_properties(bench.import_bvh PROPERTIES LABELS bench)
endif()
