# GoogleTest suites run by CTest, in folders that mirror the source tree; one
# executable per layer. LP_NUM_THREADS: lavapipe's thread count, kept to the
# machine's two cores.
include(GoogleTest)
include(${PROJECT_SOURCE_DIR}/cmake/KpeShaders.cmake)

# A pytest file as one CTest test, run by Debian's Python (/usr/bin/python3) and
# skipped (77) when it cannot import MODULES (e.g. "torch, h5py, pytest"); ARGS go
# to pytest, ENVIRONMENT to the test's properties.
function(kpe_pytest name file modules)
  cmake_parse_arguments(PYTEST "" "" "ARGS;ENVIRONMENT" ${ARGN})
  string(JOIN " " args ${PYTEST_ARGS})
  add_test(NAME ${name}
    COMMAND sh -c "/usr/bin/python3 -c 'import ${modules}' 2>/dev/null || exit 77; exec /usr/bin/python3 -m pytest -q ${args} -p no:cacheprovider \"$0\"" ${file})
  set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77)
  if(PYTEST_ENVIRONMENT)
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "${PYTEST_ENVIRONMENT}")
  endif()
endfunction()

# Engine core: catalog, closed-form phrases, the float64 oracle, conformance,
# the .npy reader.
add_executable(test_engine
  engine/base/test_closest_names.cpp
  engine/base/test_format_bytes.cpp
  engine/base/test_huge_page_buffer.cpp
  engine/base/test_number_text.cpp
  engine/io/test_npy.cpp
  engine/base/test_shown_text.cpp
  engine/base/test_thread_pool.cpp
  engine/base/test_utf8.cpp
  engine/kp/test_catalog.cpp
  engine/kp/test_extract_closed_form.cpp
  engine/kp/test_extract_sequence_rules.cpp
  engine/kp/test_extract_oracle.cpp
  engine/kp/test_extract_release_float32.cpp
  engine/kp/test_kp_compare.cpp
  engine/kp/test_official_fidelity.cpp
  engine/motion/test_conform.cpp
  engine/motion/test_motion_plausibility.cpp
)
target_link_libraries(test_engine PRIVATE kpe_engine_motion_kp GTest::gtest_main)
target_compile_definitions(test_engine PRIVATE KPE_SHARED_DIR="${KPE_SHARED_DIR}"
  KPE_RELEASED_KP_FIXTURES="${PROJECT_SOURCE_DIR}/tests/data/released_kp")
gtest_discover_tests(test_engine)

# The joint space's motion representation: round trips, canonicalisation on
# hand-built clips, one-line errors.
add_executable(test_joint engine/joint/test_motion_representation.cpp engine/joint/test_joint_steps.cpp)
target_link_libraries(test_joint PRIVATE kpe_engine_joint GTest::gtest_main)
gtest_discover_tests(test_joint TEST_PREFIX "joint.")

# KPG: prompt texts, generation against the released kpg.txt, parsing, the
# evaluation rules on hand-built KP sequences, activity and scores; motion
# descriptions and the SVG timeline.
add_executable(test_kpg engine/kpg/test_prompts.cpp engine/kpg/test_prompt_eval.cpp engine/kpg/test_describe.cpp
  engine/kpg/test_amplitude_matcher.cpp engine/kpg/test_phrase_query.cpp engine/kpg/test_run_amplitude.cpp
  engine/kpg/test_run_matching.cpp engine/kpg/test_describe_criterion.cpp
  engine/describe/test_timeline_rows.cpp)
target_link_libraries(test_kpg PRIVATE kpe_engine_kpg kpe_engine_describe GTest::gtest_main)
target_compile_definitions(test_kpg PRIVATE KPE_SHARED_DIR="${KPE_SHARED_DIR}")
gtest_discover_tests(test_kpg TEST_PREFIX "kpg.")

# Importers: BVH parsing and forward kinematics on hand-computed cases, joint
# maps, units, and physical facts of the real recordings in ../shared.
add_executable(test_import_bvh engine/import/test_bvh.cpp engine/import/test_bvh_hostile.cpp
  engine/import/test_joint_map.cpp)
target_link_libraries(test_import_bvh PRIVATE kpe_engine_import GTest::gtest_main)
target_compile_definitions(test_import_bvh PRIVATE KPE_SHARED_DIR="${KPE_SHARED_DIR}")
gtest_discover_tests(test_import_bvh TEST_PREFIX "import_bvh.")

# BVH export: the kinematic trees against the import's namings, forward
# kinematics of exported motion against its source positions, the twist of a
# bent arm in closed form, odd input, the text writer against the parser.
add_executable(test_export engine/export/test_bvh_export.cpp engine/io/test_npy_writer.cpp)
target_link_libraries(test_export PRIVATE kpe_engine_export GTest::gtest_main)
gtest_discover_tests(test_export TEST_PREFIX "export.")

# Vulkan compute runtime: device choice, memory, transfers, pipelines, command
# sequences, and the kernel layer (reflection, variants, tensor views,
# dispatch limits, buffer growth, host access), on test-only embedded shaders
# and the extraction kernels.
kpe_add_spirv_library(kpe_vulkan_test_shaders NAMESPACE vulkan_test
  SOURCES host/vulkan/shaders/runtime_saxpy.comp host/vulkan/shaders/runtime_mirror.comp
          host/vulkan/shaders/reflect_layout.comp host/vulkan/shaders/runtime_texels.comp
  INCLUDE_DIRS host/vulkan/shaders)
add_executable(test_vulkan_runtime
  host/vulkan/test_buffer_growth.cpp
  host/vulkan/test_device_kind.cpp
  host/vulkan/test_dispatch_limits.cpp
  host/vulkan/test_host_access.cpp
  host/vulkan/test_kernel_variants.cpp
  host/vulkan/test_spirv_reflect.cpp
  host/vulkan/test_tensor_view.cpp
  host/vulkan/test_validation_layer.cpp
  host/vulkan/test_vulkan_pipelines.cpp
  host/vulkan/test_vulkan_runtime.cpp
  host/vulkan/test_vulkan_selection.cpp
)
target_link_libraries(test_vulkan_runtime PRIVATE kpe_host_vulkan kpe_vulkan_test_shaders kpe_kp_shaders
  GTest::gtest_main)
gtest_discover_tests(test_vulkan_runtime TEST_PREFIX "vulkan_runtime."
  PROPERTIES ENVIRONMENT LP_NUM_THREADS=2)

# Extraction on Vulkan against the CPU reference, and dispatch planning.
add_executable(test_vulkan_extract host/extract/test_vulkan_extract.cpp host/extract/test_dispatch_plan.cpp)
target_link_libraries(test_vulkan_extract PRIVATE kpe_host_extract GTest::gtest_main)
gtest_discover_tests(test_vulkan_extract TEST_PREFIX "vulkan_extract."
  PROPERTIES ENVIRONMENT LP_NUM_THREADS=2)

# Sequences split across batches: byte-identical outputs (CPU, Vulkan, both
# profiles), verify on split batches, the peak memory of `kpe extract` and
# `kpe verify` over a 2-million-frame sequence, chunked gzip /joints read
# about once.
add_executable(test_extract_split host/extract/test_extract_split.cpp)
target_link_libraries(test_extract_split PRIVATE kpe_host_extract GTest::gtest_main)
target_compile_definitions(test_extract_split PRIVATE KPE_BINARY="$<TARGET_FILE:kpe>")
add_dependencies(test_extract_split kpe)
gtest_discover_tests(test_extract_split TEST_PREFIX "extract_split." PROPERTIES ENVIRONMENT LP_NUM_THREADS=2)

# HDF5 I/O: corpus and KP files, streamed corpora, the scale-offset encoder against HDF5's own
# filter, atomic outputs, `kpe info` descriptions, h5py interoperability
# (skipped without a Python that has h5py), untrusted inputs (FIFOs, the
# metadata probe and the strings it keeps; the timeout catches a FIFO that
# blocks).
add_executable(test_hdf5
  host/hdf5/test_atomic_output.cpp
  host/hdf5/test_corpus_writer.cpp
  host/hdf5/test_deflate_chunk_reader.cpp
  host/hdf5/test_hdf5_corpus.cpp
  host/hdf5/test_hdf5_corpus_bad_input.cpp
  host/hdf5/test_hdf5_h5py.cpp
  host/hdf5/test_hdf5_info.cpp
  host/hdf5/test_hdf5_kp.cpp
  host/hdf5/test_hdf5_scaleoffset.cpp
  host/hdf5/test_hdf5_inventory.cpp
  host/hdf5/test_untrusted_hdf5.cpp
)
target_link_libraries(test_hdf5 PRIVATE kpe_host_hdf5 kpe_engine_motion_kp GTest::gtest_main)
gtest_discover_tests(test_hdf5 TEST_PREFIX "hdf5." PROPERTIES TIMEOUT 120)

# kpe find against a frame-level scan of the same query, from its run index
# and by a scan; the index reused, rebuilt when stale or damaged.
add_executable(test_find host/find/test_find.cpp)
target_link_libraries(test_find PRIVATE kpe_host_find GTest::gtest_main)
gtest_discover_tests(test_find TEST_PREFIX "find." PROPERTIES ENVIRONMENT LP_NUM_THREADS=2)
# KPG evaluation over corpora of constructed motions with known answers.
add_executable(test_kpg_run host/kpg/test_kpg_run.cpp)
target_link_libraries(test_kpg_run PRIVATE kpe_host_kpg GTest::gtest_main)
gtest_discover_tests(test_kpg_run TEST_PREFIX "kpg_run." PROPERTIES ENVIRONMENT LP_NUM_THREADS=2)
# Run amplitudes of constructed motions with known answers, from the
# indicators of the CPU and the Vulkan extractor.
add_executable(test_amplitude_devices host/kpg/test_amplitude_devices.cpp)
target_link_libraries(test_amplitude_devices PRIVATE kpe_host_kpg GTest::gtest_main)
gtest_discover_tests(test_amplitude_devices TEST_PREFIX "amplitude_devices." PROPERTIES ENVIRONMENT LP_NUM_THREADS=2)
# Sequences split across batches in kpg eval and describe: the same samples,
# descriptions and timelines at any budget; their peak memory on a sequence
# of millions of frames.
add_executable(test_kpg_split host/kpg/test_kpg_split.cpp)
target_link_libraries(test_kpg_split PRIVATE kpe_host_kpg kpe_host_describe GTest::gtest_main)
target_compile_definitions(test_kpg_split PRIVATE KPE_BINARY="$<TARGET_FILE:kpe>")
add_dependencies(test_kpg_split kpe)
gtest_discover_tests(test_kpg_split TEST_PREFIX "kpg_split." PROPERTIES ENVIRONMENT LP_NUM_THREADS=2)

# The kpe command line, run as a user would.
add_executable(test_cli host/cli/test_cli.cpp host/cli/test_cli_dying_runs.cpp host/cli/test_cli_guidance.cpp
  host/cli/test_cli_hostile_input.cpp
  host/cli/test_cli_hostile_pickles.cpp)
target_link_libraries(test_cli PRIVATE kpe_host_extract PkgConfig::LIBZIP GTest::gtest_main)
target_compile_definitions(test_cli PRIVATE KPE_SHARED_DIR="${KPE_SHARED_DIR}")
target_compile_definitions(test_cli PRIVATE KPE_BINARY="$<TARGET_FILE:kpe>")
add_dependencies(test_cli kpe)
gtest_discover_tests(test_cli TEST_PREFIX "cli." PROPERTIES ENVIRONMENT LP_NUM_THREADS=2)
# Crafted counts, depths and sizes: BVH Frames, nesting and End Sites, .npz bombs.
target_sources(test_cli PRIVATE host/cli/test_cli_hostile_sizes.cpp)
# What import assumes (noted once, stored) and the plausibility checks: a
# z-up array, a clip in centimetres, a teleporting body.
target_sources(test_cli PRIVATE host/cli/test_cli_import_sanity.cpp)

# kpe find as a user runs it: text, --json, --limit, the index, refusals.
add_executable(test_cli_find host/cli/test_cli_find.cpp)
target_link_libraries(test_cli_find PRIVATE kpe_host_hdf5 kpe_engine_motion_kp GTest::gtest_main)
target_compile_definitions(test_cli_find PRIVATE KPE_BINARY="$<TARGET_FILE:kpe>")
add_dependencies(test_cli_find kpe)
gtest_discover_tests(test_cli_find TEST_PREFIX "cli_find." PROPERTIES ENVIRONMENT LP_NUM_THREADS=2)

# kpe import --resume against concurrent runs, kills at every write of its
# partial file (kill_at_write.c, preloaded), edited captions and damaged
# partial files.
add_library(kpe_kill_at_write MODULE support/kill_at_write.c)
target_link_libraries(kpe_kill_at_write PRIVATE ${CMAKE_DL_LIBS})
add_executable(test_cli_resume host/cli/test_cli_resume.cpp)
target_link_libraries(test_cli_resume PRIVATE kpe_host_hdf5 kpe_engine_motion_kp PkgConfig::LIBZIP GTest::gtest_main)
target_compile_definitions(test_cli_resume PRIVATE KPE_BINARY="$<TARGET_FILE:kpe>"
                           KPE_KILL_AT_WRITE_LIBRARY="$<TARGET_FILE:kpe_kill_at_write>")
add_dependencies(test_cli_resume kpe kpe_kill_at_write)
gtest_discover_tests(test_cli_resume TEST_PREFIX "cli_resume." PROPERTIES ENVIRONMENT LP_NUM_THREADS=2 TIMEOUT 120)

# kpe on inputs that used to trap it: FIFOs, outputs that are inputs, empty
# output paths, option ranges. The timeout catches a FIFO that blocks.
add_executable(test_cli_inputs host/cli/test_cli_inputs.cpp)
target_link_libraries(test_cli_inputs PRIVATE kpe_host_hdf5 kpe_engine_motion_kp GTest::gtest_main)
target_compile_definitions(test_cli_inputs PRIVATE KPE_BINARY="$<TARGET_FILE:kpe>")
add_dependencies(test_cli_inputs kpe)
gtest_discover_tests(test_cli_inputs TEST_PREFIX "cli_inputs."
  PROPERTIES ENVIRONMENT LP_NUM_THREADS=2 TIMEOUT 120)

# Outputs under attack: --memory as a ceiling, streamed samples, names given
# twice, declared-but-unstored datasets, output names too long.
add_executable(test_cli_outputs host/cli/test_cli_hostile_outputs_run.cpp)
target_link_libraries(test_cli_outputs PRIVATE kpe_host_hdf5 kpe_engine_motion_kp GTest::gtest_main)
target_compile_definitions(test_cli_outputs PRIVATE KPE_BINARY="$<TARGET_FILE:kpe>")
add_dependencies(test_cli_outputs kpe)
gtest_discover_tests(test_cli_outputs TEST_PREFIX "cli_outputs." PROPERTIES ENVIRONMENT LP_NUM_THREADS=2)

# kpe's outputs and text inputs under attack: /proc text inputs (the timeout
# catches a hang), a prompt file of a million empty lines, a sequence that
# flickers into millions of runs, names that would drive the terminal or
# break the SVG, KP rates and classes out of range, two outputs with one path.
# fatal_signals.cpp is part of the kpe binary only: built in for its terminate handler's test.
add_executable(test_cli_hostile_outputs host/cli/test_cli_hostile_outputs.cpp
  ${PROJECT_SOURCE_DIR}/host/cli/fatal_signals.cpp)
target_link_libraries(test_cli_hostile_outputs PRIVATE kpe_host_kpg kpe_host_describe GTest::gtest_main)
target_compile_definitions(test_cli_hostile_outputs PRIVATE KPE_BINARY="$<TARGET_FILE:kpe>"
  KPE_HDF5_FIXTURES="${PROJECT_SOURCE_DIR}/tests/data/hdf5")
add_dependencies(test_cli_hostile_outputs kpe)
gtest_discover_tests(test_cli_hostile_outputs TEST_PREFIX "cli_hostile_outputs."
  PROPERTIES ENVIRONMENT LP_NUM_THREADS=2 TIMEOUT 120)

# kpe kpg as a user runs it.
add_executable(test_cli_kpg host/cli/test_cli_kpg.cpp host/cli/test_cli_describe.cpp)
target_link_libraries(test_cli_kpg PRIVATE kpe_host_kpg kpe_host_describe GTest::gtest_main)
target_compile_definitions(test_cli_kpg PRIVATE KPE_BINARY="$<TARGET_FILE:kpe>" KPE_SHARED_DIR="${KPE_SHARED_DIR}"
  KPE_DESCRIBE_FIXTURES="${PROJECT_SOURCE_DIR}/tests/data/describe")
add_dependencies(test_cli_kpg kpe)
gtest_discover_tests(test_cli_kpg TEST_PREFIX "cli_kpg." PROPERTIES ENVIRONMENT LP_NUM_THREADS=2)

# Pipeline pieces: batch planning (split sequences), the bounded queues
# between stages and the progress bar.
add_executable(test_pipeline host/pipeline/test_batch_plan.cpp host/pipeline/test_bounded_queue.cpp
  host/pipeline/test_progress.cpp)
target_link_libraries(test_pipeline PRIVATE kpe_host_pipeline GTest::gtest_main)
gtest_discover_tests(test_pipeline TEST_PREFIX "pipeline.")

# Importers: HumanML3D feature recovery, the restricted unpickler, MDM's
# results (pickles written by NumPy when /usr/bin/python3 has it).
add_executable(test_import_hml3d engine/import/test_humanml3d.cpp engine/io/test_pickle.cpp)
target_link_libraries(test_import_hml3d PRIVATE kpe_engine_import GTest::gtest_main)
target_compile_definitions(test_import_hml3d PRIVATE KPE_SHARED_DIR="${KPE_SHARED_DIR}")
gtest_discover_tests(test_import_hml3d TEST_PREFIX "import_hml3d.")

# Importer pieces for SMPL-family motion: the zip reader under .npz, body
# models (rest joints, forward kinematics), parameter sequences (AMASS SMPL+H,
# SMPL-X stage II, Motion-X) on synthetic models; NumPy-written .npz files
# when /usr/bin/python3 has NumPy.
add_executable(test_import_smpl
  engine/import/test_body_model.cpp
  engine/import/test_body_model_expression.cpp
  engine/import/test_smpl_sequences.cpp
  engine/import/test_hostile_shapes.cpp
  engine/io/test_zip_archive.cpp
)
target_link_libraries(test_import_smpl PRIVATE kpe_engine_import PkgConfig::LIBZIP GTest::gtest_main)
target_compile_definitions(test_import_smpl PRIVATE KPE_SHARED_DIR="${KPE_SHARED_DIR}")
gtest_discover_tests(test_import_smpl TEST_PREFIX "import_smpl.")

# `kpe import`: every format end to end on files the tests write (BVH, .npy
# in C and Fortran order, AMASS .npz with a synthetic body model, HumanML3D
# joints and features, MDM pickles written by NumPy), names, captions, rates,
# bad files, resumes (damaged partial files through the kpe binary); the real
# recordings of ../shared/motion-samples, and the plausibility checks on them.
add_executable(test_import_run host/import/test_import_run.cpp host/import/test_import_resume.cpp
               host/import/test_import_recordings.cpp
               host/import/test_import_plausibility.cpp)
target_link_libraries(test_import_run PRIVATE kpe_host_import PkgConfig::LIBZIP GTest::gtest_main)
target_compile_definitions(test_import_run PRIVATE KPE_SHARED_DIR="${KPE_SHARED_DIR}")
target_compile_definitions(test_import_run PRIVATE KPE_BINARY="$<TARGET_FILE:kpe>")
add_dependencies(test_import_run kpe)
gtest_discover_tests(test_import_run TEST_PREFIX "import_run.")

# The decoder's ops in their CPU form against naive float64 evaluations.
add_executable(test_decode_ops_cpu engine/decode/test_decode_ops_cpu.cpp)
target_link_libraries(test_decode_ops_cpu PRIVATE kpe_engine_decode_ops GTest::gtest_main)
gtest_discover_tests(test_decode_ops_cpu TEST_PREFIX "decode_ops_cpu.")

# The CPU decoder against PyTorch's own modules (the fixtures of
# tests/data/decode, tools/make_decoder_fixtures.py), batch independence,
# the positional table, weight and latent checks.
set(KPE_DECODE_FIXTURES "${PROJECT_SOURCE_DIR}/tests/data/decode")
set(KPE_ENCODE_FIXTURES "${PROJECT_SOURCE_DIR}/tests/data/encode")
add_executable(test_decode engine/decode/test_cpu_decoder.cpp)
target_link_libraries(test_decode PRIVATE kpe_host_decode GTest::gtest_main)
target_compile_definitions(test_decode PRIVATE KPE_DECODE_FIXTURES="${KPE_DECODE_FIXTURES}")
gtest_discover_tests(test_decode TEST_PREFIX "decode.")

# The model graph's checks and every builder's graph against them.
add_executable(test_model_graph engine/model/test_graph.cpp)
target_link_libraries(test_model_graph PRIVATE kpe_engine_model GTest::gtest_main)
gtest_discover_tests(test_model_graph TEST_PREFIX "model_graph.")

# The CPU executor beyond today's decoders: cross-attention over several
# memory tokens, against closed forms on the decoder fixtures.
add_executable(test_cpu_executor engine/model/test_cpu_executor.cpp)
target_link_libraries(test_cpu_executor PRIVATE kpe_host_decode GTest::gtest_main)
target_compile_definitions(test_cpu_executor PRIVATE KPE_DECODE_FIXTURES="${KPE_DECODE_FIXTURES}")
gtest_discover_tests(test_cpu_executor TEST_PREFIX "cpu_executor.")

# The encoder's checks of its config, weights and inputs.
add_executable(test_encode_checks engine/encode/test_encoder_checks.cpp)
target_link_libraries(test_encode_checks PRIVATE kpe_engine_encoder GTest::gtest_main)
gtest_discover_tests(test_encode_checks TEST_PREFIX "encode_checks.")

# The CPU encoder against PyTorch's own classes (the fixtures of
# tests/data/encode, tools/make_encoder_fixtures.py), the exact batch
# independence of mu, closed forms.
add_executable(test_cpu_encoder engine/encode/test_cpu_encoder.cpp engine/encode/test_encoder_closed_forms.cpp)
target_link_libraries(test_cpu_encoder PRIVATE kpe_host_decode GTest::gtest_main)
target_compile_definitions(test_cpu_encoder PRIVATE KPE_DECODE_FIXTURES="${KPE_DECODE_FIXTURES}"
  KPE_ENCODE_FIXTURES="${KPE_ENCODE_FIXTURES}")
gtest_discover_tests(test_cpu_encoder TEST_PREFIX "cpu_encoder.")

# Decoder files and `kpe decode` end to end; tools/export_model.py on a
# module it builds (skipped, 77, without torch and h5py).
add_executable(test_decode_run host/decode/test_decode_run.cpp host/decode/test_decode_hostile.cpp)
target_link_libraries(test_decode_run PRIVATE kpe_host_decode GTest::gtest_main)
target_compile_definitions(test_decode_run PRIVATE KPE_DECODE_FIXTURES="${KPE_DECODE_FIXTURES}"
  KPE_BINARY="$<TARGET_FILE:kpe>")
add_dependencies(test_decode_run kpe)
gtest_discover_tests(test_decode_run TEST_PREFIX "decode_run.")
add_test(NAME decode_run.export_model_self_test
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/export_model.py --self-test)
set_tests_properties(decode_run.export_model_self_test PROPERTIES SKIP_RETURN_CODE 77)
# The exporter on hostile checkpoints and outputs (pytest; 77 without torch, h5py or pytest).
kpe_pytest(decode_run.export_model_hostile_checkpoints ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_export_model_hostile.py "torch, h5py, pytest")
# The exporter on every source (the encoder fixtures in each project's names),
# a module's hyperparameters, --check against this kpe (pytest; 77 without
# torch, h5py or pytest; the encoder --check cases skip while kpe has no encode).
kpe_pytest(decode_run.export_model_sources ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_export_model_sources.py "torch, h5py, pytest" ARGS -rs ENVIRONMENT KPE_BINARY=$<TARGET_FILE:kpe>)
# The encoder fixtures (tests/data/encode) against a float64 numpy evaluation
# of their /encoder group, and their /decoder through `kpe decode` (pytest;
# 77 without h5py, numpy or pytest).
kpe_pytest(encode_fixtures.reference ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_encoder_fixtures.py "h5py, numpy, pytest" ENVIRONMENT KPE_BINARY=$<TARGET_FILE:kpe>)

# The files of `kpe encode`: encoder weights, features in every layout, the
# output as `kpe decode` reads it.
add_executable(test_encode_files host/encode/test_encoder_file.cpp host/encode/test_features_file.cpp)
target_link_libraries(test_encode_files PRIVATE kpe_host_encode GTest::gtest_main)
target_compile_definitions(test_encode_files PRIVATE KPE_ENCODE_FIXTURES="${KPE_ENCODE_FIXTURES}")
gtest_discover_tests(test_encode_files TEST_PREFIX "encode_files.")

# `kpe encode` end to end: every PyTorch fixture on the CPU and on Vulkan,
# encode then decode against the VAE's reconstruction, a decoded file
# re-encoded; hostile inputs and outputs.
add_executable(test_encode_run host/encode/test_encode_run.cpp host/encode/test_encode_hostile.cpp)
target_link_libraries(test_encode_run PRIVATE kpe_host_encode GTest::gtest_main)
target_compile_definitions(test_encode_run PRIVATE KPE_ENCODE_FIXTURES="${KPE_ENCODE_FIXTURES}"
  KPE_DECODE_FIXTURES="${KPE_DECODE_FIXTURES}" KPE_BINARY="$<TARGET_FILE:kpe>")
add_dependencies(test_encode_run kpe)
gtest_discover_tests(test_encode_run TEST_PREFIX "encode_run." PROPERTIES ENVIRONMENT LP_NUM_THREADS=2)

# tools/train_joint_space.py: 3 steps of a tiny configuration on a tiny corpus, the export's
# names, shapes and attributes (pytest; 77 without torch, h5py, pytest or the module).
if(TARGET kpe_python)
  kpe_pytest(tools.train_joint_space ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_train_joint_space.py "torch, h5py, pytest" ENVIRONMENT "PYTHONPATH=${KPE_PYTHON_DIR}")
  # kpe reconstruct, interpolate, modify on a tiny random model against the same pipeline in
  # PyTorch (the training script's classes), CPU and every Vulkan device; bad inputs.
  kpe_pytest(tools.joint_space_commands ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_joint_space_commands.py "torch, h5py, pytest" ENVIRONMENT "PYTHONPATH=${KPE_PYTHON_DIR};KPE_BINARY=$<TARGET_FILE:kpe>;LP_NUM_THREADS=2")
  # The reference model (models/joint_space.h5) on both devices against its PyTorch classes
  # (skipped while the model is absent).
  kpe_pytest(tools.joint_space_reference_model ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_joint_space_reference_model.py "torch, h5py, pytest" ENVIRONMENT "PYTHONPATH=${KPE_PYTHON_DIR};LP_NUM_THREADS=2")
  # kpe.JointSpace: encode, decode from each memory, interpolate and modify against PyTorch.
  kpe_pytest(tools.joint_space_python ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_joint_space_python.py "torch, h5py, pytest" ENVIRONMENT "PYTHONPATH=${KPE_PYTHON_DIR};KPE_BINARY=$<TARGET_FILE:kpe>;LP_NUM_THREADS=2")
  # bench/joint_space_measurements.py's baselines, seams, masks, edits and input checks
  # against closed forms (pytest; 77 as above).
  kpe_pytest(tools.joint_space_measurements ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_joint_space_measurements.py "torch, h5py, pytest" ENVIRONMENT "PYTHONPATH=${KPE_PYTHON_DIR}")
endif()

# The decoder's ops on Vulkan against their CPU form, one harness for all.
add_executable(test_decode_ops host/decode/test_decode_ops.cpp host/decode/test_decode_ops_rows.cpp)
target_link_libraries(test_decode_ops PRIVATE kpe_host_decode_ops GTest::gtest_main)
gtest_discover_tests(test_decode_ops TEST_PREFIX "decode_ops." PROPERTIES ENVIRONMENT LP_NUM_THREADS=2)

# The Vulkan decoder against PyTorch's fixtures and the CPU decoder, batch
# independence, split and resubmitted batches, `kpe decode --device vulkan`.
add_executable(test_vulkan_decoder host/decode/test_vulkan_decoder.cpp)
target_link_libraries(test_vulkan_decoder PRIVATE kpe_host_decode GTest::gtest_main)
target_compile_definitions(test_vulkan_decoder PRIVATE KPE_DECODE_FIXTURES="${KPE_DECODE_FIXTURES}"
  KPE_BINARY="$<TARGET_FILE:kpe>")
add_dependencies(test_vulkan_decoder kpe)
gtest_discover_tests(test_vulkan_decoder TEST_PREFIX "vulkan_decoder." PROPERTIES ENVIRONMENT LP_NUM_THREADS=2)

# The Python module against the kpe command on the same data (pytest under
# the interpreter the module was built for; h5py reads the CLI's outputs).
if(TARGET kpe_python)
  execute_process(COMMAND ${KPE_PYTHON_EXECUTABLE} -c "import pytest, numpy" RESULT_VARIABLE KPE_NO_PYTEST
                  OUTPUT_QUIET ERROR_QUIET)
  if(KPE_NO_PYTEST)
    message(STATUS "Python module tests not registered: ${KPE_PYTHON_EXECUTABLE} lacks pytest or numpy (python3-pytest python3-numpy)")
  else()
    foreach(area catalog_corpus dataloader_recipe decoder describe encoder errors extract find hostile_arrays joint_space kpg view)
      add_test(NAME python.${area}
        COMMAND ${KPE_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${area}.py)
      set_tests_properties(python.${area} PROPERTIES ENVIRONMENT
        "PYTHONPATH=${KPE_PYTHON_DIR};KPE_CLI=$<TARGET_FILE:kpe>;KPE_SHARED_DIR=${KPE_SHARED_DIR};KPE_DECODE_FIXTURES=${KPE_DECODE_FIXTURES};KPE_ENCODE_FIXTURES=${KPE_ENCODE_FIXTURES};LP_NUM_THREADS=2")
    endforeach()
  endif()
endif()

# kpe export end to end: BVH through kpe import and an independent NumPy BVH reader, the
# shared samples' round trip and its error, npy and json, hostile input (pytest; 77
# without h5py, numpy or pytest).
kpe_pytest(export.cli ${CMAKE_CURRENT_SOURCE_DIR}/host/export/test_export_cli.py "h5py, numpy, pytest" ARGS -rs ENVIRONMENT "KPE_BINARY=$<TARGET_FILE:kpe>;KPE_SHARED_DIR=${KPE_SHARED_DIR}")

# The command synopsis of docs/commands.md (and README.md's short one) against every
# `kpe SUBCOMMAND --help`, both ways; every relative link of README.md and docs/ resolves.
add_test(NAME docs.synopsis
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/test_synopsis.py $<TARGET_FILE:kpe> ${PROJECT_SOURCE_DIR})

# Installing kpe as a user does: cmake --install, pip install into a venv.
add_subdirectory(install)

# The Vulkan encoder against the PyTorch fixtures of tests/data/encode, the
# CPU encoder, and itself over split batches.
add_executable(test_vulkan_encoder host/encode/test_vulkan_encoder.cpp)
target_link_libraries(test_vulkan_encoder PRIVATE kpe_host_encode_vulkan kpe_host_decode GTest::gtest_main)
target_compile_definitions(test_vulkan_encoder PRIVATE KPE_ENCODE_FIXTURES="${PROJECT_SOURCE_DIR}/tests/data/encode"
  KPE_DECODE_FIXTURES="${KPE_DECODE_FIXTURES}")
gtest_discover_tests(test_vulkan_encoder TEST_PREFIX "vulkan_encoder." PROPERTIES ENVIRONMENT LP_NUM_THREADS=2)

# The Vulkan executor against the CPU executor: decoder graphs over several
# memory tokens, labels, split submissions; refused batches.
add_executable(test_vulkan_executor host/model/test_vulkan_executor.cpp host/model/test_value_buffers.cpp)
target_link_libraries(test_vulkan_executor PRIVATE kpe_host_model kpe_host_decode GTest::gtest_main)
target_compile_definitions(test_vulkan_executor PRIVATE KPE_DECODE_FIXTURES="${KPE_DECODE_FIXTURES}")
gtest_discover_tests(test_vulkan_executor TEST_PREFIX "vulkan_executor." PROPERTIES ENVIRONMENT LP_NUM_THREADS=2)

# `kpe view`: the page's data, escaping, limits and refusals (pytest with
# h5py), and the page in headless Chromium: no error or fetch, the cursor at
# the playhead, a timeline click, the skeleton's pixels (skipped without
# chromium, failed under CI=true).
foreach(area view_page viewer_chromium)
  kpe_pytest(view.${area} ${CMAKE_CURRENT_SOURCE_DIR}/host/view/test_${area}.py "h5py, numpy, pytest" ARGS -rs ENVIRONMENT "KPE_CLI=$<TARGET_FILE:kpe>")
endforeach()
