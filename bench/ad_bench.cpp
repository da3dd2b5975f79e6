// Benchmark of the AD layer on a synthetic function of the size of one dual-kite collocation
// point (80 inputs, 55 outputs, ~1.7k operations): two rigid-body kites with rotation matrices,
// a polynomial aerodynamic model, a wind profile and tethers to a common node.
// Prints the operation count, nnz, colours and the median time of f, f+J, H, f+J+H.
#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "awefarm/ad/ad.hpp"

namespace {

using awefarm::ad::Var;

template <class T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <class T>
using Mat3 = Eigen::Matrix<T, 3, 3>;

template <class T>
Mat3<T> skew(const Vec3<T>& w) {
  Mat3<T> s;
  s << T(0.0), -w(2), w(1), w(2), T(0.0), -w(0), -w(1), w(0), T(0.0);
  return s;
}

/// Residuals of one kite (24) and its tether attachment point; inputs at x[0..38].
template <class T>
void kite(const T* x, const Vec3<T>& node, const T& tension, double side, std::vector<T>& out) {
  using std::atan;
  using std::atan2;
  using std::cos;
  using std::exp;
  using std::log;
  using std::pow;
  using std::sin;
  using std::sqrt;
  using std::tanh;
  const Vec3<T> p(x[0], x[1], x[2]), v(x[3], x[4], x[5]);
  Mat3<T> R;
  for (int i = 0; i < 9; ++i) R(i % 3, i / 3) = x[6 + i];
  const Vec3<T> w(x[15], x[16], x[17]), dp(x[18], x[19], x[20]), dv(x[21], x[22], x[23]);
  Mat3<T> dR;
  for (int i = 0; i < 9; ++i) dR(i % 3, i / 3) = x[24 + i];
  const Vec3<T> dw(x[33], x[34], x[35]);
  const T da = x[36], de = x[37], dr = x[38];

  const double mass = 36.8, span = 5.5, chord = 0.55, area = 3.0, rho = 1.225;
  const Eigen::Vector3d inertia(25.0, 32.0, 56.0);

  // wind: power-law profile u(z) = u_ref (z / z_ref)^0.15 along x, and a log correction
  const T z = 10.0 + p(2) * p(2) * 1e-3 + p(2);
  const T u = 10.0 * pow(z / 100.0, 0.15) + 0.1 * log(z / 0.1);
  const Vec3<T> wind(u, T(0.0), T(0.0));
  const Vec3<T> va = v - wind;
  const Vec3<T> vb = R.transpose() * va;
  const T airspeed = vb.norm();
  const T alpha = atan2(vb(2), vb(0));
  const T beta = atan(vb(1) / airspeed);
  const T qbar = 0.5 * rho * airspeed * airspeed;
  const T ph = w(0) * span / (2.0 * airspeed), qh = w(1) * chord / (2.0 * airspeed),
          rh = w(2) * span / (2.0 * airspeed);
  // polynomial aero model (body axes), cubic in alpha, with beta, rates and surfaces
  const T a2 = alpha * alpha, a3 = a2 * alpha, b2 = beta * beta;
  const T cx = -0.04 + 0.35 * alpha + 4.2 * a2 - 6.1 * a3 - 0.2 * b2 + 0.1 * qh - 0.03 * de * de;
  const T cy =
      -0.2 * beta + 0.05 * alpha * beta + 0.01 * ph + 0.12 * rh + 0.14 * dr - 0.02 * a2 * beta;
  const T cz = -0.1 - 5.2 * alpha + 1.1 * a2 + 2.9 * a3 - 6.4 * qh - 0.5 * de + 0.3 * alpha * de;
  const T cl = -0.05 * beta - 0.5 * ph + 0.2 * rh - 0.1 * da + 0.04 * alpha * rh - 0.01 * a2 * beta;
  const T cm = 0.02 - 0.6 * alpha - 0.3 * a2 - 11.0 * qh - 1.5 * de + 0.4 * a3;
  const T cn = 0.06 * beta - 0.01 * ph - 0.04 * rh - 0.05 * dr + 0.01 * da + 0.02 * alpha * beta;
  // stall: blend the attached-flow polynomial with a flat plate through a logistic switch
  const T sig_p = 1.0 / (1.0 + exp(-30.0 * (alpha - 0.3)));
  const T sig_m = 1.0 / (1.0 + exp(30.0 * (alpha + 0.3)));
  const T sig = sig_p + sig_m;
  const T ca = cos(alpha), sa = sin(alpha);
  const T cn_plate = 2.0 * sa * ca, ct_plate = 0.02 * ca * ca;
  const T cx_s = (1.0 - sig) * cx + sig * (-cn_plate * sa - ct_plate * ca);
  const T cz_s = (1.0 - sig) * cz + sig * (-cn_plate * ca + ct_plate * sa);
  const Vec3<T> f_aero_b = qbar * area * Vec3<T>(cx_s, cy, cz_s);
  const Vec3<T> m_aero_b = qbar * area * Vec3<T>(span * cl, chord * cm, span * cn);

  // tether: attachment point in the body, force along the node direction, drag of half a tether
  const Eigen::Vector3d r_att(0.0, side * 0.2, 0.1);
  const Vec3<T> p_att = p + R * r_att.cast<T>();
  const Vec3<T> d = p_att - node;
  const T len = d.norm();
  const Vec3<T> e = d / len;
  const Vec3<T> f_tether = -tension * len * e;
  // tether drag: 11 elements between the node and the kite, each in its own wind
  Vec3<T> f_tdrag(T(0.0), T(0.0), T(0.0));
  for (int k = 0; k < 11; ++k) {
    const double s = (k + 0.5) / 11.0;
    const Vec3<T> pk = node + s * d;
    const T zk = 10.0 + pk(2);
    const T uk = 10.0 * pow(zk / 100.0, 0.15);
    const Vec3<T> vak = s * v - Vec3<T>(uk, T(0.0), T(0.0));
    const Vec3<T> vperp = vak - vak.dot(e) * e;
    const T cd_t = 1.0 + 0.1 * tanh(vperp.squaredNorm() / 100.0);
    f_tdrag += (-0.5 * rho * cd_t * 0.004 * len / 11.0 * vperp.norm() * s) * vperp;
  }
  const Vec3<T> gravity(T(0.0), T(0.0), T(-9.81 * mass));
  const Vec3<T> f_world = R * f_aero_b + f_tether + f_tdrag + gravity;
  const Vec3<T> m_body =
      m_aero_b + r_att.cast<T>().cross(R.transpose() * (f_tether + 0.5 * f_tdrag));

  // residuals
  for (int i = 0; i < 3; ++i) out.push_back(dp(i) - v(i));
  const Vec3<T> r_v = mass * dv - f_world;
  for (int i = 0; i < 3; ++i) out.push_back(r_v(i));
  const Mat3<T> r_R = dR - R * skew(w);
  for (int i = 0; i < 9; ++i) out.push_back(r_R(i % 3, i / 3));
  const Vec3<T> jw = inertia.cast<T>().cwiseProduct(w);
  const Vec3<T> r_w = inertia.cast<T>().cwiseProduct(dw) + w.cross(jw) - m_body;
  for (int i = 0; i < 3; ++i) out.push_back(r_w(i));
  const Mat3<T> rtr = R.transpose() * R;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r <= c; ++r) out.push_back(rtr(r, c) - (r == c ? 1.0 : 0.0));
}

/// 80 inputs: kite 1 (39), kite 2 (39), main tether length and tension (2); 55 outputs.
template <class T>
std::vector<T> dual_kite(const std::vector<T>& x) {
  using std::sqrt;
  std::vector<T> out;
  out.reserve(55);
  const T l_main = x[78], tension = x[79];
  const Vec3<T> node(0.3 * l_main, T(0.0), 0.95 * l_main);
  kite(x.data(), node, tension, 1.0, out);
  kite(x.data() + 39, node, tension, -1.0, out);
  // 7 coupling constraints: tether lengths, node height, power-like terms
  const Vec3<T> p1(x[0], x[1], x[2]), p2(x[39], x[40], x[41]);
  out.push_back((p1 - node).squaredNorm() - 400.0);
  out.push_back((p2 - node).squaredNorm() - 400.0);
  out.push_back((p1 - p2).norm() - 40.0);
  out.push_back(l_main * tension - 1e3);
  out.push_back(sqrt(1.0 + x[3] * x[3] + x[4] * x[4] + x[5] * x[5]) - 30.0);
  out.push_back(sqrt(1.0 + x[42] * x[42] + x[43] * x[43] + x[44] * x[44]) - 30.0);
  out.push_back(x[36] * x[36] + x[75] * x[75] + x[37] * x[37] + x[76] * x[76]);
  return out;
}

std::vector<double> point() {
  std::vector<double> x(80, 0.0);
  for (int k = 0; k < 2; ++k) {
    double* q = x.data() + 39 * k;
    const double s = k == 0 ? 1.0 : -1.0;
    q[0] = 120.0;
    q[1] = 15.0 * s;
    q[2] = 180.0;
    q[3] = -3.0;
    q[4] = 30.0 * s;
    q[5] = 2.0;
    const double yaw = s * 1.4, pitch = 0.1, roll = s * 0.3;
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    for (int i = 0; i < 9; ++i) q[6 + i] = R(i % 3, i / 3);
    q[15] = 0.1 * s;
    q[16] = 0.05;
    q[17] = 0.8 * s;
    for (int i = 18; i < 36; ++i) q[i] = 0.01 * (i - 20);
    q[36] = 0.02 * s;
    q[37] = -0.03;
    q[38] = 0.01 * s;
  }
  x[78] = 200.0;
  x[79] = 50.0;
  return x;
}

template <class F>
double median_us(F&& f, int inner, int outer) {
  std::vector<double> t;
  for (int o = 0; o < outer; ++o) {
    const auto a = std::chrono::steady_clock::now();
    for (int i = 0; i < inner; ++i) f();
    const auto b = std::chrono::steady_clock::now();
    t.push_back(std::chrono::duration<double, std::micro>(b - a).count() / inner);
  }
  std::nth_element(t.begin(), t.begin() + outer / 2, t.end());
  return t[outer / 2];
}

}  // namespace

int main() {
  using namespace awefarm::ad;
  const std::vector<double> x0 = point();
  const auto r0 = std::chrono::steady_clock::now();
  Function f;
  std::size_t recorded_ops = 0;
  {
    Recorder rec;
    auto x = rec.independent(x0);
    auto y = dual_kite(x);
    f = rec.finish(y);
    (void)recorded_ops;
  }
  const double record_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - r0).count();
  std::vector<double> w(f.n_out());
  for (std::size_t i = 0; i < w.size(); ++i) w[i] = 1.0 + 0.01 * static_cast<double>(i);

  // correctness first: derivative check at the point
  auto rep = check_derivatives(
      f,
      [](const double* x, double* y) {
        const auto r = dual_kite(std::vector<double>(x, x + 80));
        std::copy(r.begin(), r.end(), y);
      },
      x0, w);

  Workspace ws = f.make_workspace();
  std::vector<double> fv(f.n_out()), jv(f.jacobian_pattern().nnz()), hv(f.hessian_pattern().nnz());
  const int inner = 200, outer = 31;
  const double t_f = median_us([&] { f.eval(x0, fv, ws); }, inner, outer);
  const double t_fj = median_us([&] { f.eval_jacobian(x0, fv, jv, ws); }, inner, outer);
  const double t_h = median_us([&] { f.eval_hessian(x0, w, hv, ws); }, inner, outer);
  const double t_all = median_us([&] { f.eval_all(x0, w, fv, jv, hv, ws); }, inner, outer);
  const double t_sep = median_us(
      [&] {
        f.eval_jacobian(x0, fv, jv, ws);
        f.eval_hessian(x0, w, hv, ws);
      },
      inner, outer);
  std::vector<double> xd(x0);
  const double t_double = median_us(
      [&] {
        auto r = dual_kite(xd);
        fv[0] = r[0];
      },
      inner, outer);

  std::printf("ad_bench: synthetic dual-kite point\n");
  std::printf("  inputs %zu, outputs %zu, operations %zu (recorded in %.2f ms incl. analysis)\n",
              f.n_in(), f.n_out(), f.n_ops(), record_ms);
  std::printf("  nnz J %zu, nnz lower H %zu\n", f.jacobian_pattern().nnz(),
              f.hessian_pattern().nnz());
  std::printf("  colours: J %zu, H (star) %zu, J+H combined %zu\n", f.jacobian_colours(),
              f.hessian_colours(), f.combined_colours());
  std::printf("  plain double function         %8.2f us\n", t_double);
  std::printf("  f          (eval)             %8.2f us\n", t_f);
  std::printf("  f+J        (eval_jacobian)    %8.2f us\n", t_fj);
  std::printf("  H          (eval_hessian)     %8.2f us\n", t_h);
  std::printf("  f+J+H      (eval_all)         %8.2f us\n", t_all);
  std::printf("  f+J then H (two calls)        %8.2f us\n", t_sep);
  std::printf("  derivative check: %s\n", rep.passed() ? "passed" : "FAILED");
  if (!rep.passed()) std::printf("%s", rep.to_string().c_str());
  return rep.passed() ? 0 : 1;
}
