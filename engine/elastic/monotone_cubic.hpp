#pragma once
// A torque curve through strictly increasing nodes: Fritsch-Carlson monotone cubic Hermite interpolant, its exact
// integral from phi = 0, and C1 linear continuation beyond the end nodes.
#include <array>
#include <vector>

namespace nnm {

class MonotoneCubic {
 public:
  // One polynomial piece: value(x) = sum_j c[j] u^j and integral(x) = integral_at_base + sum_j c[j] u^(j+1) / (j+1),
  // u = x - base.
  struct Piece {
    double base = 0.0;
    std::array<double, 4> c{};
    double integral_at_base = 0.0;
  };

  MonotoneCubic() = default;
  // x and y strictly increasing, same size >= 2, x.front() <= 0 <= x.back() (the caller validates; logic_error otherwise).
  MonotoneCubic(std::vector<double> x, std::vector<double> y);

  // The piece that holds x: [x_k, x_k+1) inside, the linear continuation outside.
  Piece piece_at(double x) const;
  double value(double x) const;
  double slope(double x) const;
  double integral(double x) const;          // from 0 to x; exactly 0 at x = 0
  double x_front() const { return x_.front(); }
  double x_back() const { return x_.back(); }

 private:
  Piece interval_piece(std::size_t k) const;
  std::vector<double> x_, y_, slope_, integral_;   // nodes, values, node slopes, integral from 0 at the nodes
};

}  // namespace nnm
