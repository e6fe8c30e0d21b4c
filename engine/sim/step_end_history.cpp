#include "engine/sim/step_end_history.hpp"

#include <algorithm>

namespace nnm {

StepEndHistory::StepEndHistory(int state_size, int value_size) {
  for (Node& node : nodes_) {
    node.x.resize(state_size);
    node.values.resize(value_size);
  }
  for (Eigen::VectorXd& d : differences_) d.resize(value_size);
}

void StepEndHistory::restart(double t_s, const Eigen::Ref<const Eigen::VectorXd>& x) {
  count_ = 0;
  used_ = 0;
  push(t_s, x);
}

void StepEndHistory::push(double t_s, const Eigen::Ref<const Eigen::VectorXd>& x) {
  if (count_ == kMaxNodes) std::rotate(nodes_.begin(), nodes_.begin() + 1, nodes_.end());  // swaps, no copies
  else ++count_;
  Node& node = nodes_[count_ - 1];
  node.t_s = t_s;
  node.x = x;
  node.evaluated = false;
  used_ = 0;
}

int StepEndHistory::nodes_for(int order) const { return std::min(order + 1, count_); }

double StepEndHistory::last_step_s() const {
  return count_ < 2 ? 0.0 : nodes_[count_ - 1].t_s - nodes_[count_ - 2].t_s;
}

void StepEndHistory::prepare(int order, const Evaluate& values) {
  used_ = nodes_for(order);
  const int first = count_ - used_;
  for (int j = first; j < count_; ++j) {
    Node& node = nodes_[j];
    if (!node.evaluated) values(node.t_s, node.x, node.values);
    node.evaluated = true;
  }
  // Relative to the last node, p = v_m + sum_j L_j (v_j - v_m) (the L_j sum to 1): a constant signal (a saturated
  // input, a fixed damping) stays exactly constant, and p(t_m) = v_m exactly.
  const Node& last = nodes_[count_ - 1];
  for (int j = 0; j + 1 < used_; ++j) {
    double denominator = 1.0;
    for (int i = 0; i < used_; ++i)
      if (i != j) denominator *= nodes_[first + j].t_s - nodes_[first + i].t_s;
    inverse_denominators_[j] = 1.0 / denominator;
    differences_[j] = nodes_[first + j].values - last.values;
  }
}

void StepEndHistory::interpolate(double t_s, Eigen::Ref<Eigen::VectorXd> out) const {
  const int first = count_ - used_;
  // L_j = inverse_denominator_j * prod_{i != j} (t - t_i), the product as the ones before j times the ones after.
  std::array<double, kMaxNodes> offsets{}, after{};
  for (int i = 0; i < used_; ++i) offsets[i] = t_s - nodes_[first + i].t_s;
  after[used_ - 1] = 1.0;
  for (int i = used_ - 1; i > 0; --i) after[i - 1] = after[i] * offsets[i];
  out = nodes_[count_ - 1].values;
  double before = 1.0;
  for (int j = 0; j + 1 < used_; ++j) {
    out += (inverse_denominators_[j] * before * after[j]) * differences_[j];
    before *= offsets[j];
  }
}

}  // namespace nnm
