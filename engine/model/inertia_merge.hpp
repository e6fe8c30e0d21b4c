#pragma once
// Mass-property algebra for rigidly joined links (Huygens-Steiner), used by the URDF loader and payload attachment.
#include <string>

#include "engine/model/model.hpp"

namespace nnm {

// Mass properties given in frame F, re-expressed in frame B, where X_BF places F in B.
BodyInertia transform_inertia(const BodyInertia& inertia_F, const Eigen::Isometry3d& X_BF);

// The combined mass properties of two bodies given in the same frame.
BodyInertia combine_inertia(const BodyInertia& a, const BodyInertia& b);

// Adds a rigid payload to the body carrying `link_name`; com and inertia (about the payload's COM) in that link's frame.
void attach_payload(Model& model, const std::string& link_name, double mass_kg, const Eigen::Vector3d& p_LoPcm_L,
                    const Eigen::Matrix3d& I_Pcm_L);

// Throws InputError(field) unless mass > 0 and the inertia is symmetric positive definite with principal moments
// that satisfy the triangle inequality.
void validate_inertia(const BodyInertia& inertia, const std::string& field);

}  // namespace nnm
