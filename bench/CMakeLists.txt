# Benchmarks: throughput figures, each checking its results against an
# independent evaluation before it times them (a failed check exits 1 with
# one line). With the tests, the CTest label `bench` runs each briefly on
# small sizes (ctest -L bench); they belong to the default ctest run too.
add_executable(bench_extract_cpu bench_extract_cpu.cpp)
target_link_libraries(bench_extract_cpu PRIVATE kpe_engine_motion_kp)

add_executable(bench_extract_vulkan bench_extract_vulkan.cpp)
target_link_libraries(bench_extract_vulkan PRIVATE kpe_host_extract)

add_executable(bench_kp_writer bench_kp_writer.cpp)
target_link_libraries(bench_kp_writer PRIVATE kpe_host_hdf5 kpe_engine_motion_kp)

# What the metadata probe of untrusted HDF5 inputs costs per file.
add_executable(bench_metadata_probe bench_metadata_probe.cpp)
target_link_libraries(bench_metadata_probe PRIVATE kpe_host_hdf5 kpe_engine_motion_kp)

add_executable(bench_body_model bench_body_model.cpp)
target_link_libraries(bench_body_model PRIVATE kpe_engine_import)

add_executable(bench_import_bvh bench_import_bvh.cpp)
target_link_libraries(bench_import_bvh PRIVATE kpe_engine_import)
target_compile_definitions(bench_import_bvh PRIVATE KPE_SHARED_DIR="${KPE_SHARED_DIR}")

# `kpe import` end to end: BVH recordings and thousands of small .npy files.
add_executable(bench_import bench_import.cpp)
target_link_libraries(bench_import PRIVATE kpe_host_import PkgConfig::LIBZIP)
target_compile_definitions(bench_import PRIVATE KPE_SHARED_DIR="${KPE_SHARED_DIR}")

add_executable(bench_decode bench_decode.cpp)
target_link_libraries(bench_decode PRIVATE kpe_host_decode)
target_compile_definitions(bench_decode PRIVATE KPE_DECODE_FIXTURES="${PROJECT_SOURCE_DIR}/tests/data/decode")
add_executable(bench_encode bench_encode.cpp)
target_link_libraries(bench_encode PRIVATE kpe_host_decode kpe_host_encode_vulkan)
target_compile_definitions(bench_encode PRIVATE KPE_DECODE_FIXTURES="${PROJECT_SOURCE_DIR}/tests/data/decode"
  KPE_ENCODE_FIXTURES="${PROJECT_SOURCE_DIR}/tests/data/encode")
add_executable(bench_decode_ops bench_decode_ops.cpp)
target_link_libraries(bench_decode_ops PRIVATE kpe_host_decode_ops)

add_executable(bench_kpg_eval bench_kpg_eval.cpp)
target_link_libraries(bench_kpg_eval PRIVATE kpe_host_kpg)

# kpe find over 10 M frames: the first query (the run index built), later ones.
add_executable(bench_find bench_find.cpp)
target_link_libraries(bench_find PRIVATE kpe_host_find)

if(KPE_BUILD_TESTS)
  add_test(NAME bench.extract_cpu COMMAND bench_extract_cpu 256 2 1)
  # Exits 77 without a Vulkan device (skipped), 1 when CI is set.
  add_test(NAME bench.extract_vulkan COMMAND bench_extract_vulkan --quick)
  add_test(NAME bench.kp_writer COMMAND bench_kp_writer ${CMAKE_CURRENT_BINARY_DIR} 20000 5000 2)
  add_test(NAME bench.extract_pipeline
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_extract_pipeline.sh --quick ${CMAKE_BINARY_DIR} 64)
  set_tests_properties(bench.extract_cpu bench.extract_vulkan bench.kp_writer bench.extract_pipeline
    PROPERTIES LABELS bench ENVIRONMENT LP_NUM_THREADS=2)
  set_tests_properties(bench.extract_vulkan PROPERTIES SKIP_RETURN_CODE 77)
  add_test(NAME bench.metadata_probe COMMAND bench_metadata_probe ${CMAKE_CURRENT_BINARY_DIR} 16,1000 3)
  set_tests_properties(bench.metadata_probe PROPERTIES LABELS bench)
  add_test(NAME bench.body_model COMMAND bench_body_model 2000 1)
  set_tests_properties(bench.body_model PROPERTIES LABELS bench)
  # The five /joints layouts must give the same KP file; 77 without h5py.
  add_test(NAME bench.extract_chunking
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_extract_chunking.sh ${CMAKE_BINARY_DIR} 30 16)
  set_tests_properties(bench.extract_chunking PROPERTIES LABELS bench SKIP_RETURN_CODE 77)
  add_test(NAME bench.import_bvh COMMAND bench_import_bvh 1)
  set_tests_properties(bench.import_bvh PROPERTIES LABELS bench)
  add_test(NAME bench.import COMMAND bench_import ${CMAKE_CURRENT_BINARY_DIR}/import_work 200 1)
  set_tests_properties(bench.import PROPERTIES LABELS bench)

  add_test(NAME bench.decode COMMAND bench_decode --batches 1,16 --seconds 0.2)
  set_tests_properties(bench.decode PROPERTIES LABELS bench)
  add_test(NAME bench.encode COMMAND bench_encode --batches 1,16 --seconds 0.2)
  set_tests_properties(bench.encode PROPERTIES LABELS bench)
  # Exits 77 without a Vulkan device, 1 when CI is set.
  add_test(NAME bench.encode_vulkan COMMAND bench_encode --device vulkan --batches 1,16 --seconds 0.2)
  set_tests_properties(bench.encode_vulkan PROPERTIES LABELS bench ENVIRONMENT LP_NUM_THREADS=2 SKIP_RETURN_CODE 77)
  # Exits 77 without a Vulkan device, 1 when CI is set.
  add_test(NAME bench.decode_vulkan COMMAND bench_decode --device vulkan --batches 1,16 --seconds 0.2)
  set_tests_properties(bench.decode_vulkan PROPERTIES LABELS bench ENVIRONMENT LP_NUM_THREADS=2 SKIP_RETURN_CODE 77)
  # Exits 77 without a Vulkan device (after the CPU figures), 1 when CI is set.
  add_test(NAME bench.decode_ops COMMAND bench_decode_ops --quick)
  set_tests_properties(bench.decode_ops PROPERTIES LABELS bench ENVIRONMENT LP_NUM_THREADS=2 SKIP_RETURN_CODE 77)

  # The lent-GPU script itself, at its small sizes; 77 without a device.
  add_test(NAME bench.device_check COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/device_check.sh --quick ${CMAKE_BINARY_DIR})
  set_tests_properties(bench.device_check PROPERTIES LABELS bench ENVIRONMENT LP_NUM_THREADS=2 SKIP_RETURN_CODE 77)

  add_test(NAME bench.kpg_eval COMMAND bench_kpg_eval --motions 400 --repeats 1 --dir ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(bench.kpg_eval PROPERTIES LABELS bench)
  add_test(NAME bench.find COMMAND bench_find --frames 30000 --indicators --dir ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(bench.find PROPERTIES LABELS bench)
endif()

# kpe.extract from Python (the module must be built); the released PyTorch
# extraction only with --released DIR, by hand.
if(KPE_BUILD_TESTS AND TARGET kpe_python)
  add_test(NAME bench.python_extract
    COMMAND ${KPE_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bench_python_extract.py --quick)
  set_tests_properties(bench.python_extract PROPERTIES LABELS bench ENVIRONMENT "PYTHONPATH=${KPE_PYTHON_DIR}")
endif()

# The joint space's measurements (bench/joint_space_measurements.py) on a tiny
# model trained on six ../shared clips; 77 (skipped) without them or torch.
if(KPE_BUILD_TESTS AND TARGET kpe_python)
  add_test(NAME bench.joint_space_measurements
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/joint_space_quick.sh ${CMAKE_BINARY_DIR} ${KPE_SHARED_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/joint_space_quick)
  set_tests_properties(bench.joint_space_measurements PROPERTIES LABELS bench SKIP_RETURN_CODE 77
    ENVIRONMENT LP_NUM_THREADS=2)
endif()
