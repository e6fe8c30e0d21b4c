#include "engine/modes/dormand_prince_853.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "engine/common/errors.hpp"

namespace nnm {

namespace {

// The tableau of dop853.f (Hairer's code for the book), 0-based stage indices: stage 13 is F(Y_new), the next step's
// first stage; 14 .. 16 serve the dense output only. The system is autonomous, so the nodes c_i are not needed.
constexpr int kDenseStages = 16;
using Row = std::array<double, kDenseStages>;

constexpr std::array<Row, 15> kA = {{
    {},
    {5.26001519587677318785587544488e-2},
    {1.97250569845378994544595329183e-2, 5.91751709536136983633785987549e-2},
    {2.95875854768068491816892993775e-2, 0, 8.87627564304205475450678981324e-2},
    {2.41365134159266685502369798665e-1, 0, -8.84549479328286085344864962717e-1, 9.24834003261792003115737966543e-1},
    {3.7037037037037037037037037037e-2, 0, 0, 1.70828608729473871279604482173e-1,
     1.25467687566822425016691814123e-1},
    {3.7109375e-2, 0, 0, 1.70252211019544039314978060272e-1, 6.02165389804559606850219397283e-2, -1.7578125e-2},
    {3.70920001185047927108779319836e-2, 0, 0, 1.70383925712239993810214054705e-1, 1.07262030446373284651809199168e-1,
     -1.53194377486244017527936158236e-2, 8.27378916381402288758473766002e-3},
    {6.24110958716075717114429577812e-1, 0, 0, -3.36089262944694129406857109825e0, -8.68219346841726006818189891453e-1,
     2.75920996994467083049415600797e1, 2.01540675504778934086186788979e1, -4.34898841810699588477366255144e1},
    {4.77662536438264365890433908527e-1, 0, 0, -2.48811461997166764192642586468e0, -5.90290826836842996371446475743e-1,
     2.12300514481811942347288949897e1, 1.52792336328824235832596922938e1, -3.32882109689848629194453265587e1,
     -2.03312017085086261358222928593e-2},
    {-9.3714243008598732571704021658e-1, 0, 0, 5.18637242884406370830023853209e0, 1.09143734899672957818500254654e0,
     -8.14978701074692612513997267357e0, -1.85200656599969598641566180701e1, 2.27394870993505042818970056734e1,
     2.49360555267965238987089396762e0, -3.0467644718982195003823669022e0},
    {2.27331014751653820792359768449e0, 0, 0, -1.05344954667372501984066689879e1, -2.00087205822486249909675718444e0,
     -1.79589318631187989172765950534e1, 2.79488845294199600508499808837e1, -2.85899827713502369474065508674e0,
     -8.87285693353062954433549289258e0, 1.23605671757943030647266201528e1, 6.43392746015763530355970484046e-1},
    {},  // stage 13: F(Y_new)
    {5.61675022830479523392909219681e-2, 0, 0, 0, 0, 0, 2.53500210216624811088794765333e-1,
     -2.46239037470802489917441475441e-1, -1.24191423263816360469010140626e-1, 1.5329179827876569731206322685e-1,
     8.20105229563468988491666602057e-3, 7.56789766054569976138603589584e-3, -8.298e-3},
    {3.18346481635021405060768473261e-2, 0, 0, 0, 0, 2.83009096723667755288322961402e-2,
     5.35419883074385676223797384372e-2, -5.49237485713909884646569340306e-2, 0, 0, -1.08347328697249322858509316994e-4,
     3.82571090835658412954920192323e-4, -3.40465008687404560802977114492e-4, 1.41312443674632500278074618366e-1},
}};
constexpr Row kA16 = {-4.28896301583791923408573538692e-1, 0, 0, 0, 0, -4.69762141536116384314449447206e0,
                      7.68342119606259904184240953878e0, 4.06898981839711007970213554331e0,
                      3.56727187455281109270669543021e-1, 0, 0, 0, -1.39902416515901462129418009734e-3,
                      2.9475147891527723389556272149e0, -9.15095847217987001081870187138e0};

// Weights of order 8, and of the order-5 estimator (their difference from the weights).
constexpr Row kB = {5.42937341165687622380535766363e-2, 0, 0, 0, 0, 4.45031289275240888144113950566e0,
                    1.89151789931450038304281599044e0, -5.8012039600105847814672114227e0,
                    3.1116436695781989440891606237e-1, -1.52160949662516078556178806805e-1,
                    2.01365400804030348374776537501e-1, 4.47106157277725905176885569043e-2};
constexpr Row kE5 = {0.1312004499419488073250102996e-01, 0, 0, 0, 0, -0.1225156446376204440720569753e+01,
                     -0.4957589496572501915214079952e+00, 0.1664377182454986536961530415e+01,
                     -0.3503288487499736816886487290e+00, 0.3341791187130174790297318841e+00,
                     0.8192320648511571246570742613e-01, -0.2235530786388629525884427845e-01};
// The order-3 estimator: the weights minus these on stages 1, 9 and 12.
constexpr double kBhh1 = 0.244094488188976377952755905512, kBhh9 = 0.733846688281611857341361741547,
                 kBhh12 = 0.220588235294117647058823529412e-01;

// The dense output's coefficients d_4 .. d_7 (stages 1, 6 .. 16).
constexpr std::array<Row, 4> kD = {{
    {-0.84289382761090128651353491142e+01, 0, 0, 0, 0, 0.56671495351937776962531783590e+00,
     -0.30689499459498916912797304727e+01, 0.23846676565120698287728149680e+01, 0.21170345824450282767155149946e+01,
     -0.87139158377797299206789907490e+00, 0.22404374302607882758541771650e+01, 0.63157877876946881815570249290e+00,
     -0.88990336451333310820698117400e-01, 0.18148505520854727256656404962e+02, -0.91946323924783554000451984436e+01,
     -0.44360363875948939664310572000e+01},
    {0.10427508642579134603413151009e+02, 0, 0, 0, 0, 0.24228349177525818288430175319e+03,
     0.16520045171727028198505394887e+03, -0.37454675472269020279518312152e+03, -0.22113666853125306036270938578e+02,
     0.77334326684722638389603898808e+01, -0.30674084731089398182061213626e+02, -0.93321305264302278729567221706e+01,
     0.15697238121770843886131091075e+02, -0.31139403219565177677282850411e+02, -0.93529243588444783865713862664e+01,
     0.35816841486394083752465898540e+02},
    {0.19985053242002433820987653617e+02, 0, 0, 0, 0, -0.38703730874935176555105901742e+03,
     -0.18917813819516756882830838328e+03, 0.52780815920542364900561016686e+03, -0.11573902539959630126141871134e+02,
     0.68812326946963000169666922661e+01, -0.10006050966910838403183860980e+01, 0.77771377980534432092869265740e+00,
     -0.27782057523535084065932004339e+01, -0.60196695231264120758267380846e+02, 0.84320405506677161018159903784e+02,
     0.11992291136182789328035130030e+02},
    {-0.25693933462703749003312586129e+02, 0, 0, 0, 0, -0.15418974869023643374053993627e+03,
     -0.23152937917604549567536039109e+03, 0.35763911791061412378285349910e+03, 0.93405324183624310003907691704e+02,
     -0.37458323136451633156875139351e+02, 0.10409964950896230045147246184e+03, 0.29840293426660503123344363579e+02,
     -0.43533456590011143754432175058e+02, 0.96324553959188282948394950600e+02, -0.39177261675615439165231486172e+02,
     -0.14972683625798562581422125276e+03},
}};

// Hairer's step controller: safety 0.9, the step changes by a factor in [1/3, 6], never grows right after a rejection.
constexpr double kSafety = 0.9, kMinScale = 1.0 / 3.0, kMaxScale = 6.0;

// Hairer's interpolant (dop853.f, CONTD8) at theta in [0, 1] of its step, from its coefficients (rows x 8).
void interpolate(const Eigen::MatrixXd& dense, double theta, Eigen::Ref<Eigen::VectorXd> y) {
  const double eta = 1.0 - theta;
  y = dense.col(7);
  for (int d = 6; d >= 1; --d) y = dense.col(d) + ((d % 2 == 0) ? theta : eta) * y;
  y = dense.col(0) + theta * y;
}

}  // namespace

void DenseTrajectory::state(double t_s, Eigen::Ref<Eigen::VectorXd> y) const {
  const auto after = std::upper_bound(start_s_.begin(), start_s_.end(), t_s);
  const std::size_t k = after == start_s_.begin() ? 0 : static_cast<std::size_t>(after - start_s_.begin()) - 1;
  interpolate(coefficients_[k], (t_s - start_s_[k]) / h_s_[k], y);
}

void DenseTrajectory::clear() {
  start_s_.clear();
  h_s_.clear();
}

void DenseTrajectory::append(double start_s, double h_s, const Eigen::MatrixXd& coefficients) {
  if (coefficients_.size() <= start_s_.size()) coefficients_.emplace_back();
  coefficients_[start_s_.size()] = coefficients;
  start_s_.push_back(start_s);
  h_s_.push_back(h_s);
}

DormandPrince853::DormandPrince853(int rows, int columns, MatrixRhs rhs, StateRhs state_rhs,
                                   const std::atomic<bool>* cancel)
    : rows_(rows), columns_(columns), rhs_(std::move(rhs)), state_rhs_(std::move(state_rhs)), cancel_(cancel) {
  for (Eigen::MatrixXd* m : {&Y_, &Y_new_, &Y_stage_, &F_new_, &increment_, &error3_, &error5_})
    m->resize(rows, columns);
  for (Eigen::MatrixXd& k : k_) k.resize(rows, columns);
  for (Eigen::VectorXd& d : dense_stage_) d.resize(rows);
  dense_.resize(rows, 8);
  y_dense_work_.resize(rows);
  f_dense_work_.resize(rows);
}

void DormandPrince853::try_step(double h) {
  // k_[0] = F(Y_) is known; k_[i] holds stage i + 1.
  for (int i = 1; i < kStages; ++i) {
    Y_stage_ = Y_;
    for (int j = 0; j < i; ++j)
      if (kA[i][j] != 0.0) Y_stage_.noalias() += (h * kA[i][j]) * k_[j];
    rhs_(Y_stage_, k_[i]);
  }
  increment_ = kB[0] * k_[0];
  error5_ = kE5[0] * k_[0];
  for (int j = 5; j < kStages; ++j) {
    increment_.noalias() += kB[j] * k_[j];
    error5_.noalias() += kE5[j] * k_[j];
  }
  error3_ = increment_ - kBhh1 * k_[0] - kBhh9 * k_[8] - kBhh12 * k_[11];
  Y_new_ = Y_ + h * increment_;
}

double DormandPrince853::error_norm(double h, const DormandPrinceTolerances& tolerances) const {
  // Hairer's combination of the two estimators: |h| e5^2 / sqrt(N (e5^2 + 0.01 e3^2)), each a weighted sum of squares.
  double e3 = 0.0, e5 = 0.0;
  int entries = rows_;
  for (int r = 0; r < rows_; ++r) {
    const double scale = tolerances.atol(r) + tolerances.rtol * std::max(std::abs(Y_(r, 0)), std::abs(Y_new_(r, 0)));
    e3 += std::pow(error3_(r, 0) / scale, 2);
    e5 += std::pow(error5_(r, 0) / scale, 2);
  }
  if (tolerances.sensitivity_tol > 0.0) {
    entries += rows_ * (columns_ - 1);
    for (int c = 1; c < columns_; ++c)
      for (int r = 0; r < rows_; ++r) {
        const double scale = tolerances.sensitivity_tol * (1.0 + std::max(std::abs(Y_(r, c)), std::abs(Y_new_(r, c))));
        e3 += std::pow(error3_(r, c) / scale, 2);
        e5 += std::pow(error5_(r, c) / scale, 2);
      }
  }
  const double denominator = e5 + 0.01 * e3;
  if (!std::isfinite(denominator)) return std::numeric_limits<double>::infinity();
  return denominator > 0.0 ? std::abs(h) * e5 / std::sqrt(entries * denominator) : 0.0;
}

double DormandPrince853::initial_step(double t_end_s, const DormandPrinceTolerances& tolerances) {
  // Hairer's guess: a step whose Euler error and whose second-derivative term are both about 1 % of the tolerance.
  const Eigen::VectorXd y0 = Y_.col(0), f0 = k_[0].col(0);
  const Eigen::ArrayXd scale = tolerances.atol.array() + tolerances.rtol * y0.array().abs();
  const double norm_y = (y0.array() / scale).matrix().norm(), norm_f = (f0.array() / scale).matrix().norm();
  double h = (norm_y <= 1e-5 || norm_f <= 1e-5) ? 1e-6 * t_end_s : 0.01 * norm_y / norm_f;
  h = std::min(h, t_end_s);
  y_dense_work_ = y0 + h * f0;
  state_rhs_(y_dense_work_, f_dense_work_);
  const double second = ((f_dense_work_ - f0).array() / scale).matrix().norm() / h;
  const double largest = std::max(second, norm_f);
  const double h1 = largest <= 1e-15 ? std::max(1e-6 * t_end_s, 1e-3 * h) : std::pow(0.01 / largest, 1.0 / 8.0);
  return std::min({100.0 * h, h1, t_end_s});
}

void DormandPrince853::prepare_dense_output(double h) {
  // Three more stages on the state column, then the coefficients of Hairer's interpolant (dop853.f, CONTD8).
  const auto stage = [this](int j) -> Eigen::Ref<const Eigen::VectorXd> {
    if (j == 12) return F_new_.col(0);
    if (j >= 13) return dense_stage_[j - 13];
    return k_[j].col(0);
  };
  for (int s = 13; s < kDenseStages; ++s) {
    const Row& a = s < 15 ? kA[s] : kA16;
    y_dense_work_ = Y_.col(0);
    for (int j = 0; j < s; ++j)
      if (a[j] != 0.0) y_dense_work_.noalias() += (h * a[j]) * stage(j);
    state_rhs_(y_dense_work_, dense_stage_[s - 13]);
  }
  const Eigen::VectorXd difference = Y_new_.col(0) - Y_.col(0);
  dense_.col(0) = Y_.col(0);
  dense_.col(1) = difference;
  dense_.col(2) = h * k_[0].col(0) - difference;
  dense_.col(3) = difference - h * F_new_.col(0) - dense_.col(2);
  for (int d = 0; d < 4; ++d) {
    dense_.col(4 + d).setZero();
    for (int j = 0; j < kDenseStages; ++j)
      if (kD[d][j] != 0.0) dense_.col(4 + d).noalias() += (h * kD[d][j]) * stage(j);
  }
}

void DormandPrince853::integrate(const Eigen::MatrixXd& Y0, double t_end_s, const DormandPrinceTolerances& tolerances,
                                 const Eigen::VectorXd& output_times_s, Eigen::MatrixXd& state_outputs,
                                 DenseTrajectory* trajectory) {
  Y_ = Y0;
  if (trajectory) trajectory->clear();
  rhs_(Y_, k_[0]);
  steps_ = 0;
  state_outputs.resize(rows_, output_times_s.size());
  double t = 0.0, h = initial_step(t_end_s, tolerances);
  bool rejected = false;
  Eigen::Index next_output = 0;
  while (t < t_end_s) {
    if (cancel_ && cancel_->load(std::memory_order_relaxed)) throw IntegrationInterrupted();
    if (steps_ >= max_steps) throw IntegrationError("more than " + std::to_string(max_steps) + " steps");
    const bool last = t + 1.01 * h >= t_end_s;
    if (last) h = t_end_s - t;
    if (!(h > 1e-14 * t_end_s)) throw IntegrationError("step size fell below rounding at t = " + std::to_string(t));
    try_step(h);
    const double error = error_norm(h, tolerances);
    if (!(error <= 1.0)) {
      h *= std::max(kSafety * std::pow(error, -1.0 / 8.0), kMinScale);  // an infinite error scales by kMinScale
      rejected = true;
      continue;
    }
    rhs_(Y_new_, F_new_);
    const double t_new = last ? t_end_s : t + h;
    if (trajectory || (next_output < output_times_s.size() && output_times_s(next_output) < t_new)) {
      prepare_dense_output(h);
      if (trajectory) trajectory->append(t, h, dense_);
    }
    for (; next_output < output_times_s.size() && output_times_s(next_output) <= t_new; ++next_output) {
      if (output_times_s(next_output) >= t_new)
        state_outputs.col(next_output) = Y_new_.col(0);
      else
        interpolate(dense_, (output_times_s(next_output) - t) / h, state_outputs.col(next_output));
    }
    const double scale = error == 0.0 ? kMaxScale : std::clamp(kSafety * std::pow(error, -1.0 / 8.0), kMinScale, kMaxScale);
    std::swap(Y_, Y_new_);
    std::swap(k_[0], F_new_);
    t = t_new;
    ++steps_;
    h *= rejected ? std::min(scale, 1.0) : scale;
    rejected = false;
  }
}

}  // namespace nnm
