# GoogleTest suites run by CTest, in folders that mirror the source tree; one
# executable per layer. LP_NUM_THREADS: lavapipe's thread count, kept to the
# machine's two cores.
include(GoogleTest)
include(${PROJECT_SOURCE_DIR}/cmake/KpeShaders.cmake)

# Engine core: catalog, closed-form phrases, the float64 oracle, conformance.
add_executable(test_engine
  engine/base/test_format_bytes.cpp
  engine/kp/test_catalog.cpp
  engine/kp/test_extract_closed_form.cpp
  engine/kp/test_extract_oracle.cpp
  engine/kp/test_kp_compare.cpp
  engine/motion/test_conform.cpp
)
target_link_libraries(test_engine PRIVATE kpe_engine GTest::gtest_main)
target_compile_definitions(test_engine PRIVATE KPE_SHARED_DIR="${KPE_SHARED_DIR}")
gtest_discover_tests(test_engine)

# Vulkan compute runtime: device choice, memory, transfers, pipelines, command
# sequences, on test-only embedded shaders.
kpe_add_spirv_library(kpe_vulkan_test_shaders
  SOURCES host/vulkan/shaders/runtime_saxpy.comp host/vulkan/shaders/runtime_mirror.comp
  INCLUDE_DIRS host/vulkan/shaders)
add_executable(test_vulkan_runtime host/vulkan/test_vulkan_runtime.cpp)
target_link_libraries(test_vulkan_runtime PRIVATE kpe_vulkan kpe_vulkan_test_shaders GTest::gtest_main)
gtest_discover_tests(test_vulkan_runtime TEST_PREFIX "vulkan_runtime."
  PROPERTIES ENVIRONMENT LP_NUM_THREADS=2)

# Extraction on Vulkan against the CPU reference, and dispatch planning.
add_executable(test_vulkan_extract host/extract/test_vulkan_extract.cpp host/extract/test_dispatch_plan.cpp)
target_link_libraries(test_vulkan_extract PRIVATE kpe_host GTest::gtest_main)
gtest_discover_tests(test_vulkan_extract TEST_PREFIX "vulkan_extract."
  PROPERTIES ENVIRONMENT LP_NUM_THREADS=2)

# HDF5 I/O: corpus and KP files, the scale-offset encoder against HDF5's own
# filter, atomic outputs, `kpe info` descriptions, h5py interoperability
# (skipped without a Python that has h5py).
add_executable(test_hdf5
  host/hdf5/test_hdf5_corpus.cpp
  host/hdf5/test_hdf5_h5py.cpp
  host/hdf5/test_hdf5_info.cpp
  host/hdf5/test_hdf5_kp.cpp
  host/hdf5/test_hdf5_scaleoffset.cpp
)
target_link_libraries(test_hdf5 PRIVATE kpe_host_hdf5 kpe_engine GTest::gtest_main)
gtest_discover_tests(test_hdf5 TEST_PREFIX "hdf5.")

# The kpe command line, run as a user would.
add_executable(test_cli host/cli/test_cli.cpp)
target_link_libraries(test_cli PRIVATE kpe_host GTest::gtest_main)
target_compile_definitions(test_cli PRIVATE KPE_BINARY="$<TARGET_FILE:kpe>")
add_dependencies(test_cli kpe)
gtest_discover_tests(test_cli TEST_PREFIX "cli." PROPERTIES ENVIRONMENT LP_NUM_THREADS=2)

# Importer pieces for SMPL-family motion: the zip reader under .npz, body
# models (rest joints, forward kinematics), parameter sequences (AMASS SMPL+H,
# SMPL-X stage II, Motion-X) on synthetic models; NumPy-written .npz files
# when /usr/bin/python3 has NumPy.
add_executable(test_import_smpl
  engine/import/test_body_model.cpp
  engine/io/test_zip_archive.cpp
)
target_link_libraries(test_import_smpl PRIVATE kpe_import PkgConfig::LIBZIP GTest::gtest_main)
target_compile_definitions(test_import_smpl PRIVATE KPE_SHARED_DIR="${KPE_SHARED_DIR}")
gtest_discover_tests(test_import_smpl TEST_PREFIX "import_smpl.")
