// The shape of HumanML3D's motion representation: its 22 joints, its
// 263-column feature rows (`new_joint_vecs`) and its 20 fps. The facts that
// importers (engine/import/humanml3d_features.h), decoders of kind humanml3d
// and their checks share, below all of them.
#pragma once

namespace kpe {

inline constexpr int kHumanml3dJoints = 22;
inline constexpr int kHumanml3dFeatureWidth = 263;
// Root (4) and ric (21 x 3) columns: all that recovery reads.
inline constexpr int kHumanml3dRootRicWidth = 4 + (kHumanml3dJoints - 1) * 3;
inline constexpr double kHumanml3dFps = 20.0;

}  // namespace kpe
