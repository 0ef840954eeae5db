# Device-independent core, one folder per layer:
#   base/    what every layer uses (errors, sizes and input content in messages, UTF-8
#            checks and what a stored name or caption may hold, the thread pool): kpe_engine_base
#   io/      file formats read without their home tools: .npy through a
#            ByteReader (kpe_engine_motion_kp); restricted pickles (the opcode machine and
#            the NumPy reconstruction apart), zip (kpe_engine_import)
#   motion/  joints, skeletons, conformance to KP form, procedural sample motion,
#            whether imported joints can be a body (plausibility), unit guesses
#   kp/      the phrase catalog and its texts, the CPU extractor, comparisons
#   kpg/     KPG prompts (generation, parsing), their evaluation rules, the
#            activity measure and the score: kpe_engine_kpg
#   describe/ KP sequences as text and as an SVG timeline: kpe_engine_describe
#   import/  readers of real motion formats into source-form joints: kpe_engine_import
#   export/  BVH of joint positions (hierarchy, solved rotations, text): kpe_engine_export
#   joint/   the joint space's motion representation: kpe_engine_joint
add_library(kpe_engine_base STATIC
  base/closest_names.cpp
  base/corpus_text.cpp
  base/format_bytes.cpp
  base/number_text.cpp
  base/huge_page_buffer.cpp
  base/shown_text.cpp
  base/thread_pool.cpp
  base/utf8.cpp
)
target_link_libraries(kpe_engine_base PUBLIC Threads::Threads)

add_library(kpe_engine_motion_kp STATIC
  io/byte_reader.cpp
  io/npy.cpp
  io/npy_writer.cpp
  io/regular_file.cpp
  io/whole_file.cpp
  kp/catalog.cpp
  kp/extract.cpp
  kp/extract_cpu.cpp
  kp/kp_compare.cpp
  kp/phrase_availability.cpp
  kp/phrase_plan.cpp
  motion/conform.cpp
  motion/corpus_checks.cpp
  motion/conform_batch.cpp
  motion/joints.cpp
  motion/kinematic_tree.cpp
  motion/motion.cpp
  motion/motion_plausibility.cpp
  motion/skeleton.cpp
  motion/synthetic_motion.cpp
  motion/unit_guess.cpp
)
target_link_libraries(kpe_engine_motion_kp PUBLIC kpe_engine_base Eigen3::Eigen Threads::Threads)
# errno is never read; without this, every std::sqrt keeps its errno path and
# the extraction loops cannot vectorise.
target_compile_options(kpe_engine_motion_kp PRIVATE -fno-math-errno)
# The official profile's float32 arithmetic rounds as the released code's
# only uncontracted (engine/kp/release_float32.h).
set_source_files_properties(kp/extract_cpu.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
target_compile_definitions(kpe_engine_motion_kp PUBLIC KPE_VERSION="${PROJECT_VERSION}")

# The motion-KP joint space: its motion representation (15 fps, canonicalised
# clips, and back to world joints), its model and the runner of its networks
# (E_m, E_p, D_m, D_p from [z_m], [z_p], [z_m, z_p]), frame rates, gaps and
# seams, random masks, KP edits: kpe_engine_joint.
add_library(kpe_engine_joint STATIC
  joint/feature_interpolation.cpp
  joint/frame_mask.cpp
  joint/frame_times.cpp
  joint/gaps.cpp
  joint/joint_space.cpp
  joint/joint_space_model.cpp
  joint/kp_edit.cpp
  joint/masked_kp.cpp
  joint/motion_representation.cpp
)
target_link_libraries(kpe_engine_joint PUBLIC kpe_engine_motion_kp kpe_engine_encoder kpe_engine_decoder)

# libzip reads .npz containers. GLOBAL: the tests write zips with it too.
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET GLOBAL libzip)

# Readers of motion formats that other tools write (the engine half of
# `kpe import`): source-form joints, fps, axes and units for conformance.
add_library(kpe_engine_import STATIC
  import/body_model.cpp
  import/body_model_file.cpp
  import/bvh_fk.cpp
  import/bvh_parser.cpp
  import/bvh_source.cpp
  import/bvh_units.cpp
  import/captions.cpp
  import/humanml3d_features.cpp
  import/humanml3d_source.cpp
  import/import_options.cpp
  import/imported_motion.cpp
  import/joint_map.cpp
  import/mdm_results.cpp
  import/mdm_source.cpp
  import/named_arrays.cpp
  import/npy_source.cpp
  import/npz_arrays.cpp
  import/smpl_sequences.cpp
  import/smpl_source.cpp
  import/source_files.cpp
  import/source_readers.cpp
  io/pickle.cpp
  io/pickle_machine.cpp
  io/pickle_numpy.cpp
  io/zip_archive.cpp
)
target_link_libraries(kpe_engine_import PUBLIC kpe_engine_motion_kp PRIVATE PkgConfig::LIBZIP)
# Neither errno nor an FP exception is ever read: without -fno-math-errno the
# forward-kinematics loops keep their errno paths, and without
# -fno-trapping-math GCC will not if-convert the selects of the lane loops in
# body_model.cpp; either way they stay scalar.
target_compile_options(kpe_engine_import PRIVATE -fno-math-errno -fno-trapping-math)

# Writers of motion for other tools (the engine half of `kpe export`): a
# skeleton's BVH hierarchy, rotations solved from joint positions, BVH text.
add_library(kpe_engine_export STATIC
  export/bvh_export.cpp
  export/bvh_writer.cpp
  export/euler_zxy.cpp
  export/export_hierarchy.cpp
  export/pose_solver.cpp
)
target_link_libraries(kpe_engine_export PUBLIC kpe_engine_import kpe_engine_motion_kp)

# The batched transformer decoder's ops in their CPU form (decode/ops/): each
# inner loop built for AVX2+FMA and for baseline x86-64, chosen when the
# process starts, so the binary runs on any x86-64 at full speed on the CPUs
# that have AVX2.
add_library(kpe_engine_decode_ops STATIC
  decode/ops/add_sequence_rows.cpp
  decode/ops/cpu_kernels.cpp
  decode/ops/cpu_kernels_baseline.cpp
  decode/ops/layer_norm.cpp
  decode/ops/linear.cpp
  decode/ops/packed_offsets.cpp
  decode/ops/self_attention.cpp
  decode/ops/cross_attention.cpp
  decode/ops/indexed_rows.cpp
)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_sources(kpe_engine_decode_ops PRIVATE decode/ops/cpu_kernels_avx2.cpp)
  set_source_files_properties(decode/ops/cpu_kernels_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
  target_compile_definitions(kpe_engine_decode_ops PRIVATE KPE_DECODE_AVX2)
endif()
target_link_libraries(kpe_engine_decode_ops PUBLIC kpe_engine_motion_kp kpe_engine_base Eigen3::Eigen)
# Without -fno-trapping-math GCC keeps the selects of GELU and ReLU scalar.
target_compile_options(kpe_engine_decode_ops PRIVATE -O3 -fno-math-errno -fno-trapping-math)

# The transformer decoder on those ops: configs, weights and latents as the
# engine checks them (with the checks every transformer shares,
# model/weight_checks), the positional table (the CPU decoder is kpe_engine_model's).
add_library(kpe_engine_decoder STATIC
  decode/decoder.cpp
  decode/decoder_config.cpp
  decode/decoder_weights.cpp
  decode/latents.cpp
  decode/positional_encoding.cpp
  model/weight_checks.cpp
)
target_link_libraries(kpe_engine_decoder PUBLIC kpe_engine_decode_ops kpe_engine_motion_kp)

# The transformer encoders: configs, weights and inputs as the engine checks
# them (the checks shared with the decoder are model/weight_checks).
add_library(kpe_engine_encoder STATIC
  encode/encoder.cpp
  encode/encoder_config.cpp
  encode/encoder_weights.cpp
)
target_link_libraries(kpe_engine_encoder PUBLIC kpe_engine_decoder)

# One model graph for every transformer (model/graph.h): the graph and its
# checks, the weight blocks it reads, the builders of each architecture's
# graph (model/builders/), the CPU executor and the CPU decoder and encoder on it.
add_library(kpe_engine_model STATIC
  decode/cpu_decoder.cpp
  encode/cpu_encoder.cpp
  model/builders/decoder_graph.cpp
  model/builders/decoder_layer.cpp
  model/builders/encoder_graph.cpp
  model/builders/encoder_layer.cpp
  model/builders/graph_steps.cpp
  model/builders/skip_stack.cpp
  model/cpu_executor.cpp
  model/graph.cpp
  model/weight_block.cpp
)
target_link_libraries(kpe_engine_model PUBLIC kpe_engine_encoder)

# The Kinematic Prompt Generation benchmark, device-independent: prompt texts
# from the catalog, parsing, the evaluation rules on KP sequences, scoring.
add_library(kpe_engine_kpg STATIC
  kpg/activity.cpp
  kpg/amplitude_criterion.cpp
  kpg/amplitude_matcher.cpp
  kpg/amplitude_defaults.cpp
  kpg/kpg_score.cpp
  kpg/motion_intensity.cpp
  kpg/motion_scorer.cpp
  kpg/phrase_query.cpp
  kpg/phrase_runs.cpp
  kpg/prompt.cpp
  kpg/prompt_eval.cpp
  kpg/prompt_generation.cpp
  kpg/prompt_parser.cpp
  kpg/run_amplitude.cpp
  kpg/run_matching.cpp
)
target_link_libraries(kpe_engine_kpg PUBLIC kpe_engine_motion_kp)

# Motion descriptions: phrase runs as sentences, the KP timeline as SVG.
add_library(kpe_engine_describe STATIC
  describe/kp_difference.cpp
  describe/kp_timeline_svg.cpp
  describe/motion_description.cpp
  describe/salient_rows.cpp
  describe/timeline_rows.cpp
)
target_link_libraries(kpe_engine_describe PUBLIC kpe_engine_kpg)
