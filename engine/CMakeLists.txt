# Device-independent core: joints, skeletons, the phrase catalog, the corpus
# model and the CPU reference extraction.
add_library(kpe_engine STATIC
  catalog.cpp
  conform.cpp
  extract.cpp
  extract_cpu.cpp
  phrase_plan.cpp
  joints.cpp
  kp_compare.cpp
  motion.cpp
  skeleton.cpp
  synthetic_motion.cpp
)
target_link_libraries(kpe_engine PUBLIC Eigen3::Eigen Threads::Threads)
# errno is never read; without this, every std::sqrt keeps its errno path and
# the extraction loops cannot vectorise.
target_compile_options(kpe_engine PRIVATE -fno-math-errno)
target_compile_definitions(kpe_engine PUBLIC KPE_VERSION="${PROJECT_VERSION}")
