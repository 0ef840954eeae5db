# Host side: the Vulkan runtime, HDF5 I/O, the extraction scheduler and the
# kpe command line. One library block per layer.

# Vulkan compute runtime: devices, memory, pipelines, command sequences, and
# the kernel layer on top (SPIR-V reflection, variants, tensor views, dispatch
# limits).
add_library(kpe_host_vulkan STATIC
  vulkan/allocator.cpp
  vulkan/buffer.cpp
  vulkan/buffer_growth.cpp
  vulkan/command_sequence.cpp
  vulkan/context.cpp
  vulkan/descriptor_arena.cpp
  vulkan/device.cpp
  vulkan/device_features.cpp
  vulkan/device_info.cpp
  vulkan/device_kind.cpp
  vulkan/device_select.cpp
  vulkan/dispatch_limits.cpp
  vulkan/free_list.cpp
  vulkan/host_access.cpp
  vulkan/instance.cpp
  vulkan/kernel.cpp
  vulkan/pipeline.cpp
  vulkan/pipeline_cache.cpp
  vulkan/result.cpp
  vulkan/spec_constant.cpp
  vulkan/spirv_reflect.cpp
  vulkan/tensor_view.cpp
  vulkan/validation_messages.cpp
)
target_link_libraries(kpe_host_vulkan PUBLIC kpe_engine_base Vulkan::Vulkan)

# HDF5 I/O: corpus and KP files, atomic outputs, our own parallel chunk
# encoders (scale-offset, shuffle, deflate) feeding H5Dwrite_chunk, our own
# parallel inflate of gzip /joints chunks from H5Dread_chunk (libdeflate:
# 2-3x zlib's inflate, which a one-stream chunk cannot spread over cores).
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
add_library(kpe_host_hdf5 STATIC
  hdf5/atomic_output.cpp
  hdf5/chunk_filters.cpp
  hdf5/chunk_writer.cpp
  hdf5/contained_call.cpp
  hdf5/corpus_file.cpp
  hdf5/corpus_writer.cpp
  hdf5/resumable_import_record.cpp
  hdf5/resume_record_slots.cpp
  hdf5/deflate_chunk_reader.cpp
  hdf5/growing_dataset.cpp
  hdf5/file_info.cpp
  hdf5/h5.cpp
  hdf5/hdf5_input.cpp
  hdf5/hdf5_inventory.cpp
  hdf5/kp_checks.cpp
  hdf5/kp_file.cpp
  hdf5/kp_reader.cpp
  hdf5/kp_writer.cpp
  hdf5/live_temp_files.cpp
  hdf5/metadata_probe.cpp
  hdf5/name_listing.cpp
  hdf5/partial_file_lock.cpp
  hdf5/same_file.cpp
  hdf5/scaleoffset_int8.cpp
  hdf5/stored_values.cpp
  hdf5/sequence_names.cpp
  hdf5/sequence_offsets.cpp
  hdf5/temp_output_name.cpp
  hdf5/variable_strings.cpp
)
target_link_libraries(kpe_host_hdf5 PUBLIC kpe_engine_motion_kp kpe_host_pipeline hdf5::hdf5 ZLIB::ZLIB PkgConfig::LIBDEFLATE
  nlohmann_json::nlohmann_json Threads::Threads)

# Pipeline pieces every bulk run uses: bounded queues between stages, batch
# planning, progress on a terminal.
add_library(kpe_host_pipeline STATIC
  pipeline/batch_plan.cpp
  pipeline/progress.cpp
)
target_link_libraries(kpe_host_pipeline PUBLIC Threads::Threads)

# Import runtime (`kpe import`): the streamed corpus build over the engine's
# source readers (engine/import), its fingerprint for --resume.
add_library(kpe_host_import STATIC
  import/import_fingerprint.cpp
  import/import_run.cpp
)
target_link_libraries(kpe_host_import PUBLIC kpe_engine_import kpe_host_hdf5 kpe_host_pipeline)

# Extraction runtime: the Vulkan extractor, batch and dispatch planning, the
# extract/verify pipelines.
add_library(kpe_host_extract STATIC
  extract/dispatch_plan.cpp
  extract/extract_run.cpp
  extract/extractor_factory.cpp
  extract/sequence_height.cpp
  extract/verify_run.cpp
  extract/vulkan_extractor.cpp
)
target_link_libraries(kpe_host_extract PUBLIC kpe_engine_motion_kp kpe_engine_kpg kpe_host_vulkan kpe_host_hdf5 kpe_host_pipeline kpe_kp_shaders)

# Decoding runtime: weights, latents and output files, the decoder choice,
# the Vulkan decoder on the ops of kpe_host_decode_ops, the decode pipeline.
add_library(kpe_host_decode STATIC
  decode/decode_output.cpp
  decode/decode_run.cpp
  decode/decoder_factory.cpp
  decode/decoder_file.cpp
  decode/device_choice.cpp
  decode/h5_arrays.cpp
  decode/latents_file.cpp
  decode/vulkan_decoder.cpp
  decode/weights_group.cpp
)
target_link_libraries(kpe_host_decode PUBLIC kpe_engine_decoder kpe_engine_model kpe_host_model kpe_engine_import kpe_host_hdf5 kpe_host_pipeline)

# Encoding runtime: encoder weights, features and output files, the encoder
# choice, the encode pipeline.
add_library(kpe_host_encode STATIC
  encode/encode_output.cpp
  encode/encode_run.cpp
  encode/encoder_factory.cpp
  encode/encoder_file.cpp
  encode/features_file.cpp
)
target_link_libraries(kpe_host_encode PUBLIC kpe_engine_model kpe_host_encode_vulkan kpe_host_decode)

# The joint space's commands: model files, masks, the network choice, the
# batch pipeline and the runs of reconstruct, interpolate and modify.
add_library(kpe_host_joint STATIC
  joint/joint_batch.cpp
  joint/joint_run.cpp
  joint/joint_space_file.cpp
  joint/mask_file.cpp
  joint/network_factory.cpp
)
target_link_libraries(kpe_host_joint PUBLIC kpe_host_extract kpe_host_encode kpe_engine_joint)

# `kpe export`: a corpus's sequences as BVH, .npy or JSON files, a file each.
add_library(kpe_host_export STATIC
  export/export_paths.cpp
  export/export_run.cpp
  export/motion_json.cpp
)
target_link_libraries(kpe_host_export PUBLIC kpe_engine_export kpe_host_hdf5 kpe_host_pipeline nlohmann_json::nlohmann_json)

# KPG evaluation and motion descriptions over files (extraction on a device)
# and their reports.
add_library(kpe_host_kpg STATIC
  kpg/kpg_eval_run.cpp
  kpg/kpg_report.cpp
)
target_link_libraries(kpe_host_kpg PUBLIC kpe_host_extract kpe_engine_kpg)

# kpe describe over a KP file or a corpus: the run and its JSON.
add_library(kpe_host_describe STATIC
  describe/describe_json.cpp
  describe/describe_run.cpp
)
target_link_libraries(kpe_host_describe PUBLIC kpe_host_extract kpe_engine_kpg kpe_engine_describe)

# kpe find: the input read in batches, the runs of a query's columns, the
# run index, the run.
add_library(kpe_host_find STATIC
  find/column_runs.cpp
  find/find_input.cpp
  find/find_run.cpp
  find/run_index.cpp
)
target_link_libraries(kpe_host_find PUBLIC kpe_host_extract kpe_engine_kpg)

# The viewer of `kpe view` and kpe.view: its page sources (view/viewer.html,
# viewer.css, viewer.js) embedded as strings at build time, the data of the
# sequences shown, the page.
set(KPE_VIEWER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/view/viewer.html ${CMAKE_CURRENT_SOURCE_DIR}/view/viewer.css
    ${CMAKE_CURRENT_SOURCE_DIR}/view/viewer_scene.js ${CMAKE_CURRENT_SOURCE_DIR}/view/viewer_timeline.js
    ${CMAKE_CURRENT_SOURCE_DIR}/view/viewer.js)
set(KPE_VIEWER_ASSETS ${CMAKE_CURRENT_BINARY_DIR}/view/viewer_assets.cpp)
add_custom_command(OUTPUT ${KPE_VIEWER_ASSETS}
  COMMAND ${CMAKE_COMMAND} -DOUT=${KPE_VIEWER_ASSETS} -DNAMESPACE=kpe
          "-DFUNCTIONS=viewer_html=${CMAKE_CURRENT_SOURCE_DIR}/view/viewer.html|viewer_css=${CMAKE_CURRENT_SOURCE_DIR}/view/viewer.css|viewer_scene_js=${CMAKE_CURRENT_SOURCE_DIR}/view/viewer_scene.js|viewer_timeline_js=${CMAKE_CURRENT_SOURCE_DIR}/view/viewer_timeline.js|viewer_js=${CMAKE_CURRENT_SOURCE_DIR}/view/viewer.js"
          -P ${PROJECT_SOURCE_DIR}/cmake/KpeEmbedText.cmake
  DEPENDS ${KPE_VIEWER_SOURCES} ${PROJECT_SOURCE_DIR}/cmake/KpeEmbedText.cmake
  VERBATIM)
add_library(kpe_host_view STATIC
  view/view_data.cpp
  view/view_page.cpp
  view/viewed_motion.cpp
  ${KPE_VIEWER_ASSETS}
)
target_link_libraries(kpe_host_view PUBLIC kpe_host_extract kpe_host_describe kpe_engine_describe)

# The kpe command line, built at the top of the build tree.
add_executable(kpe
  cli/main.cpp
  cli/common_options.cpp
  cli/criterion_options.cpp
  cli/fatal_signals.cpp
  cli/resource_errors.cpp
  cli/decode_command.cpp
  cli/describe_command.cpp
  cli/encode_command.cpp
  cli/export_command.cpp
  cli/extract_command.cpp
  cli/find_command.cpp
  cli/joint_commands.cpp
  cli/joint_options.cpp
  cli/import_command.cpp
  cli/info_command.cpp
  cli/kpg_command.cpp
  cli/sample_command.cpp
  cli/verify_command.cpp
  cli/view_command.cpp
)
target_link_libraries(kpe PRIVATE kpe_host_extract kpe_host_import kpe_host_decode kpe_host_encode kpe_host_joint kpe_host_kpg kpe_host_describe kpe_host_find
                      kpe_host_view
                      CLI11::CLI11)
set_target_properties(kpe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(kpe PRIVATE kpe_host_export)
# Installed as bin/kpe, with its --help text (every subcommand's) as the
# documentation in share/doc/kpe/kpe-help.txt.
set(KPE_HELP_TEXT ${CMAKE_BINARY_DIR}/doc/kpe-help.txt)
add_custom_command(OUTPUT ${KPE_HELP_TEXT}
  COMMAND ${CMAKE_COMMAND} -DKPE=$<TARGET_FILE:kpe> -DOUTPUT=${KPE_HELP_TEXT}
          -P ${PROJECT_SOURCE_DIR}/cmake/KpeHelpText.cmake
  DEPENDS kpe ${PROJECT_SOURCE_DIR}/cmake/KpeHelpText.cmake)
add_custom_target(kpe_help_text ALL DEPENDS ${KPE_HELP_TEXT})
install(TARGETS kpe RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${KPE_HELP_TEXT} DESTINATION ${CMAKE_INSTALL_DOCDIR})

# The batched decoder's ops on Vulkan, one class per kernel of
# shaders/decode/, each recording into a caller's command sequence.
add_library(kpe_host_decode_ops STATIC
  decode/ops/add_sequence_rows_op.cpp
  decode/ops/cross_attention_op.cpp
  decode/ops/indexed_rows_op.cpp
  decode/ops/layer_norm_op.cpp
  decode/ops/linear_op.cpp
  decode/ops/op_support.cpp
  decode/ops/self_attention_op.cpp
)
target_link_libraries(kpe_host_decode_ops PUBLIC kpe_engine_decode_ops kpe_host_vulkan kpe_decode_shaders)

# A model graph (engine/model/graph.h) on a Vulkan device, on the decoder's ops.
add_library(kpe_host_model STATIC
  model/device_weights.cpp
  model/submission_rows.cpp
  model/value_buffers.cpp
  model/vulkan_executor.cpp
)
target_link_libraries(kpe_host_model PUBLIC kpe_engine_model kpe_host_decode_ops kpe_host_pipeline)

# The encoders on a Vulkan device: their graphs on the Vulkan executor.
add_library(kpe_host_encode_vulkan STATIC
  encode/vulkan_encoder.cpp
)
target_link_libraries(kpe_host_encode_vulkan PUBLIC kpe_host_model kpe_engine_encoder)

# The Python module kpe over these libraries.
add_subdirectory(python)
