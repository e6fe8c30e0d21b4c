#include "engine/model/inertia_merge.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "engine/common/errors.hpp"
#include "engine/common/given_text.hpp"

namespace nnm {
namespace {
// Inertia of a point mass at r about the origin: m (r.r I - r r^T).
Eigen::Matrix3d point_mass_inertia(double mass_kg, const Eigen::Vector3d& r) {
  return mass_kg * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
}
}  // namespace

BodyInertia transform_inertia(const BodyInertia& inertia_F, const Eigen::Isometry3d& X_BF) {
  BodyInertia inertia_B;
  inertia_B.mass_kg = inertia_F.mass_kg;
  inertia_B.p_BoBcm_B = X_BF * inertia_F.p_BoBcm_B;
  const Eigen::Matrix3d R_BF = X_BF.linear();
  inertia_B.I_Bcm_B = R_BF * inertia_F.I_Bcm_B * R_BF.transpose();
  return inertia_B;
}

BodyInertia combine_inertia(const BodyInertia& a, const BodyInertia& b) {
  const double mass_kg = a.mass_kg + b.mass_kg;
  if (mass_kg <= 0.0) return BodyInertia{};
  BodyInertia sum;
  sum.mass_kg = mass_kg;
  sum.p_BoBcm_B = (a.mass_kg * a.p_BoBcm_B + b.mass_kg * b.p_BoBcm_B) / mass_kg;
  sum.I_Bcm_B = a.I_Bcm_B + point_mass_inertia(a.mass_kg, a.p_BoBcm_B - sum.p_BoBcm_B) + b.I_Bcm_B +
                point_mass_inertia(b.mass_kg, b.p_BoBcm_B - sum.p_BoBcm_B);
  return sum;
}

void attach_payload(Model& model, const std::string& link_name, double mass_kg, const Eigen::Vector3d& p_LoPcm_L,
                    const Eigen::Matrix3d& I_Pcm_L) {
  const int frame = model.frame_index(link_name);
  if (frame < 0) throw InputError("payload.link", "no link named " + quoted_given(link_name));
  const BodyInertia payload_L{mass_kg, p_LoPcm_L, I_Pcm_L};
  validate_inertia(payload_L, "payload");
  const int body = model.frames[frame].body;
  if (body < 0) return;  // carried by the fixed base: no effect on the dynamics
  BodyInertia& target = model.bodies[body].inertia;
  target = combine_inertia(target, transform_inertia(payload_L, model.frames[frame].X_BF));
}

void validate_inertia(const BodyInertia& inertia, const std::string& field) {
  if (!std::isfinite(inertia.mass_kg) || inertia.mass_kg <= 0.0)
    throw InputError(field + ".mass", "mass must be positive and finite, got " + std::to_string(inertia.mass_kg));
  if (!inertia.p_BoBcm_B.allFinite() || !inertia.I_Bcm_B.allFinite())
    throw InputError(field, "centre of mass and inertia must be finite");
  const Eigen::Matrix3d& I = inertia.I_Bcm_B;
  const double scale = I.cwiseAbs().maxCoeff();
  if ((I - I.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale)
    throw InputError(field + ".inertia", "inertia matrix is not symmetric");
  const Eigen::Vector3d principal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
  if (!(principal.minCoeff() > 0.0))
    throw InputError(field + ".inertia", "inertia matrix is not positive definite");
  // Relative slack for moments of a thin rod or disc, which meet the inequality with equality.
  const double slack = 1e-9 * principal.sum();
  for (int i = 0; i < 3; ++i) {
    if (principal[i] > principal[(i + 1) % 3] + principal[(i + 2) % 3] + slack)
      throw InputError(field + ".inertia", "principal moments break the triangle inequality");
  }
}

}  // namespace nnm
