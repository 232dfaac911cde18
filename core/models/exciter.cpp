#include "core/models/exciter.hpp"

#include <algorithm>
#include <cmath>

namespace wadc {
namespace {

class FirstOrder final : public Exciter {
 public:
  explicit FirstOrder(const FirstOrderExciter& p) : p_(p) {}
  int num_states() const override { return 1; }
  double Initialize(double efd0, double v0, double* x) const override {
    x[0] = efd0;
    return v0 + efd0 / p_.ka;
  }
  double FieldVoltage(const double* x, double, double) const override { return x[0]; }
  void Derivatives(const double* x, double v, double v_ref, double* dx) const override {
    dx[0] = (-x[0] + p_.ka * (v_ref - v)) / p_.ta_s;
  }

 private:
  FirstOrderExciter p_;
};

// No exciter: the field voltage stays at its initial value; V_ref has no effect.
class ConstantField final : public Exciter {
 public:
  int num_states() const override { return 1; }
  double Initialize(double efd0, double v0, double* x) const override {
    x[0] = efd0;
    return v0;
  }
  double FieldVoltage(const double* x, double, double) const override { return x[0]; }
  void Derivatives(const double*, double, double, double* dx) const override { dx[0] = 0.0; }
};

// IEEE DC1 as PST's exc_dc12 has it (the source data's model), without the lead-lag (T_B =
// T_C = 0 in the data): regulator V_R held within its limits (its derivative is zeroed at a
// limit, the continuous form of PST's clamp), exciter T_E dE_fd/dt = V_R - (K_E + S_E) E_fd
// with PST's saturation S_E = A exp(B |E_fd|) sign(E_fd), B = ln(SE2 E2 / (SE1 E1)) /
// (E2 - E1), A = SE1 / exp(B E1), and rate feedback K_F s / (1 + s T_F).
// States: E_fd, V_R, R_f (and V_TR when T_R > 0).
class Dc1 final : public Exciter {
 public:
  explicit Dc1(const DataExciter& p) : p_(p) {
    sat_b_ = std::log(p.se2 * p.e2 / (p.se1 * p.e1)) / (p.e2 - p.e1);
    sat_a_ = p.se1 / std::exp(sat_b_ * p.e1);
  }
  int num_states() const override { return p_.tr_s > 0.0 ? 4 : 3; }
  double Initialize(double efd0, double v0, double* x) const override {
    x[0] = efd0;
    x[1] = (p_.ke + Saturation(efd0)) * efd0;
    x[2] = p_.kf / p_.tf_s * efd0;
    if (p_.tr_s > 0.0) x[3] = v0;
    return v0 + x[1] / p_.ka;
  }
  double FieldVoltage(const double* x, double, double) const override { return x[0]; }
  void Derivatives(const double* x, double v, double v_ref, double* dx) const override {
    const double efd = x[0], vr = x[1], rf = x[2];
    const double v_meas = p_.tr_s > 0.0 ? x[3] : v;
    const double v_feedback = p_.kf / p_.tf_s * efd - rf;
    dx[0] = (vr - (p_.ke + Saturation(efd)) * efd) / p_.te_s;
    double dvr = (p_.ka * (v_ref - v_meas - v_feedback) - vr) / p_.ta_s;
    if ((vr >= p_.vr_max && dvr > 0.0) || (vr <= p_.vr_min && dvr < 0.0)) dvr = 0.0;
    dx[1] = dvr;
    dx[2] = (p_.kf / p_.tf_s * efd - rf) / p_.tf_s;
    if (p_.tr_s > 0.0) dx[3] = (v - x[3]) / p_.tr_s;
  }

 private:
  double Saturation(double efd) const {
    return sat_a_ * std::exp(sat_b_ * std::abs(efd)) * (efd < 0.0 ? -1.0 : 1.0);
  }
  DataExciter p_;
  double sat_a_ = 0.0, sat_b_ = 0.0;
};

// Static exciter (PST smpexc with T_A = 0): E_fd = K_A (V_ref - V_TR), clamped.
class Static final : public Exciter {
 public:
  explicit Static(const DataExciter& p) : p_(p) {}
  int num_states() const override { return 1; }
  double Initialize(double efd0, double v0, double* x) const override {
    x[0] = v0;
    return v0 + efd0 / p_.ka;
  }
  double FieldVoltage(const double* x, double, double v_ref) const override {
    return std::clamp(p_.ka * (v_ref - x[0]), p_.vr_min, p_.vr_max);
  }
  void Derivatives(const double* x, double v, double, double* dx) const override {
    dx[0] = (v - x[0]) / p_.tr_s;
  }

 private:
  DataExciter p_;
};

}  // namespace

std::unique_ptr<Exciter> MakeFirstOrderExciter(const FirstOrderExciter& p) {
  return std::make_unique<FirstOrder>(p);
}

std::unique_ptr<Exciter> MakeDataExciter(const DataExciter& p) {
  switch (p.type) {
    case DataExciter::Type::kDc1:
      return std::make_unique<Dc1>(p);
    case DataExciter::Type::kStatic:
      return std::make_unique<Static>(p);
    case DataExciter::Type::kNone:
      break;
  }
  return std::make_unique<ConstantField>();
}

}  // namespace wadc
