# Device-independent core, one folder per layer:
#   base/    what every layer uses (errors, sizes in messages): kpe_base
#   motion/  joints, skeletons, conformance to KP form, procedural sample motion
#   kp/      the phrase catalog and its texts, the CPU extractor, comparisons
#   io/      container formats under the importers (zip archives)
#   import/  motion formats to source-rate joint arrays: kpe_import
add_library(kpe_base STATIC
  base/format_bytes.cpp
)
target_link_libraries(kpe_base PUBLIC Threads::Threads)

add_library(kpe_engine STATIC
  kp/catalog.cpp
  kp/extract.cpp
  kp/extract_cpu.cpp
  kp/kp_compare.cpp
  kp/phrase_plan.cpp
  motion/conform.cpp
  motion/joints.cpp
  motion/motion.cpp
  motion/skeleton.cpp
  motion/synthetic_motion.cpp
)
target_link_libraries(kpe_engine PUBLIC kpe_base Eigen3::Eigen Threads::Threads)
# errno is never read; without this, every std::sqrt keeps its errno path and
# the extraction loops cannot vectorise.
target_compile_options(kpe_engine PRIVATE -fno-math-errno)
target_compile_definitions(kpe_engine PUBLIC KPE_VERSION="${PROJECT_VERSION}")

# libzip reads .npz containers. GLOBAL: the tests write zips with it too.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET GLOBAL libzip)

add_library(kpe_import STATIC
  import/body_model.cpp
  import/named_arrays.cpp
  import/smpl_sequences.cpp
  io/zip_archive.cpp
)
target_link_libraries(kpe_import PUBLIC kpe_engine PRIVATE PkgConfig::LIBZIP)
# No FP exception is ever read: without -fno-trapping-math GCC will not
# if-convert the selects of the lane loops in body_model.cpp, and they stay
# scalar.
target_compile_options(kpe_import PRIVATE -fno-math-errno -fno-trapping-math)
