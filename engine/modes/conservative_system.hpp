#pragma once
// A conservative mechanical system M(q) q'' + C(q, q') q' + dV/dq = 0 (physics.md eq. 4): what the mode code needs.
// Implementations keep a mutable workspace, so one instance serves one thread: clone() for each other thread.
#include <Eigen/Core>
#include <memory>
#include <optional>

namespace nnm {

class ConservativeSystem {
 public:
  using ConstVector = const Eigen::Ref<const Eigen::VectorXd>&;
  virtual ~ConservativeSystem() = default;

  virtual int dof() const = 0;
  // An independent copy with its own workspace.
  virtual std::unique_ptr<ConservativeSystem> clone() const = 0;

  // M(q), symmetric positive definite.
  virtual const Eigen::MatrixXd& mass_matrix(ConstVector q) = 0;
  // V(q) [J].
  virtual double potential(ConstVector q) = 0;
  // dV/dq [N m].
  virtual const Eigen::VectorXd& potential_gradient(ConstVector q) = 0;
  // d^2V/dq^2 [N m/rad].
  virtual const Eigen::MatrixXd& potential_hessian(ConstVector q) = 0;
  // q'' = M^-1 (-C q' - dV/dq).
  virtual const Eigen::VectorXd& acceleration(ConstVector q, ConstVector v) = 0;
  // q'' and its exact partial derivatives (the Jacobian of the variational equations).
  virtual void acceleration_derivatives(ConstVector q, ConstVector v, Eigen::Ref<Eigen::VectorXd> qdd,
                                        Eigen::Ref<Eigen::MatrixXd> dqdd_dq, Eigen::Ref<Eigen::MatrixXd> dqdd_dv) = 0;
  // Position of a task-space point (a robot's TCP) in the base frame, when the system has one.
  virtual std::optional<Eigen::Vector3d> tcp_position(ConstVector /*q*/) { return std::nullopt; }

  // 1/2 v^T M(q) v + V(q) [J].
  double energy(ConstVector q, ConstVector v) { return 0.5 * v.dot(mass_matrix(q) * v) + potential(q); }
};

}  // namespace nnm
