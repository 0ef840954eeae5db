# Benchmarks: throughput figures, never run by the tests.
add_executable(bench_extract_cpu bench_extract_cpu.cpp)
target_link_libraries(bench_extract_cpu PRIVATE kpe_engine)

add_executable(bench_extract_vulkan bench_extract_vulkan.cpp)
target_link_libraries(bench_extract_vulkan PRIVATE kpe_host)

add_executable(bench_kp_writer bench_kp_writer.cpp)
target_link_libraries(bench_kp_writer PRIVATE kpe_host_hdf5 kpe_engine)

add_executable(bench_body_model bench_body_model.cpp)
target_link_libraries(bench_body_model PRIVATE kpe_import)
