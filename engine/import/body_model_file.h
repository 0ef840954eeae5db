// The --body-model file: the .npz form of an SMPL-family model (what the
// smplx package's downloads ship as SMPLX_*.npz). A .pkl model is refused
// with how to get the .npz: the pickles hold chumpy objects and scipy
// sparse matrices that only Python reconstructs.
#pragma once

#include <string>

#include "engine/import/body_model.h"

namespace kpe {

BodyModel read_body_model_file(const std::string& path);

}  // namespace kpe
