#pragma once
// Signals of the state (a frame's input, energy, TCP ...) at the integrator's last step ends since its last restart,
// and the polynomial through the last q + 1 of them inside the last step: the Lagrange interpolant of the same degree
// q as the integrator's dense output of the state in that step. A node's values are evaluated only when an
// interpolation first needs them, so that steps without frames cost a copy of the state.
#include <Eigen/Core>
#include <array>
#include <functional>

namespace nnm {

class StepEndHistory {
 public:
  static constexpr int kMaxNodes = 6;  // BDF's highest order, 5, plus one
  // values(t_s, x, out): the signals at (t_s, x), out of size value_size.
  using Evaluate = std::function<void(double t_s, const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> out)>;

  StepEndHistory(int state_size, int value_size);

  // Forgets every node and starts again at (t_s, x): the integrator restarted (the dynamics changed there).
  void restart(double t_s, const Eigen::Ref<const Eigen::VectorXd>& x);
  // A new step end, after the last node in time.
  void push(double t_s, const Eigen::Ref<const Eigen::VectorXd>& x);
  // Nodes of the interpolant of degree `order`, fewer while the history since the restart is shorter.
  int nodes_for(int order) const;
  // The time between the last two nodes (0 with one node).
  double last_step_s() const;
  // Evaluates the missing values of the last nodes_for(order) nodes; interpolate() then uses those nodes.
  void prepare(int order, const Evaluate& values);
  // The prepared interpolant at t_s (within the last step: between the last two nodes), into out.
  void interpolate(double t_s, Eigen::Ref<Eigen::VectorXd> out) const;

 private:
  struct Node {
    double t_s = 0.0;
    Eigen::VectorXd x, values;
    bool evaluated = false;
  };
  std::array<Node, kMaxNodes> nodes_;   // oldest first
  int count_ = 0;
  int used_ = 0;                        // nodes of the prepared interpolant, the last ones
  std::array<double, kMaxNodes> inverse_denominators_{};  // 1 / prod_{i != j} (t_j - t_i) over the used nodes
  std::array<Eigen::VectorXd, kMaxNodes> differences_;    // values_j - values of the last node
};

}  // namespace nnm
