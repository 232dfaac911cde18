#include "core/models/machine_model.hpp"

#include <numbers>

#include "core/error.hpp"

namespace wadc {

using Complex = std::complex<double>;

Complex ToDq(Complex network_phasor, double delta) {
  return network_phasor * std::polar(1.0, std::numbers::pi / 2.0 - delta);
}

Complex FromDq(Complex dq_phasor, double delta) {
  return dq_phasor * std::polar(1.0, delta - std::numbers::pi / 2.0);
}

MachineModel::MachineModel(const Case& c, std::vector<Generator> generators)
    : generators_(std::move(generators)), omega0_(c.omega0()) {
  RequireMachineDynamics(c);
  const int n = num_generators();
  source_impedance_.resize(n);
  p_mech_.resize(n);
  v_ref_.resize(n);
}

void MachineModel::TerminalPhasors(const Case& c, const PowerFlowResult& pf, Eigen::VectorXcd* v,
                                   Eigen::VectorXcd* i) const {
  const int n = num_generators();
  v->resize(n);
  i->resize(n);
  const Eigen::VectorXcd bus_v = pf.Voltage();
  for (int g = 0; g < n; ++g) {
    const int b = c.BusIndex(generators_[g].bus);
    (*v)(g) = bus_v(b);
    (*i)(g) = std::conj(Complex(pf.p_gen(b), pf.q_gen(b)) / bus_v(b));
  }
}

int MachineModel::generator_of_state(int k) const {
  int g = 0;
  while (g + 1 < num_generators() && first_state_[g + 1] <= k) ++g;
  return g;
}

double MachineModel::SwingAcceleration(int g, double omega, double p_elec,
                                       const MachineInputs& in) const {
  const Generator& gen = generators_[g];
  const double p_mech = p_mech_(g) + (in.dp_mech.size() ? in.dp_mech(g) : 0.0);
  return omega0_ / (2.0 * gen.h_s) * (p_mech - p_elec - gen.d_pu * omega / omega0_);
}

namespace {
double InputOf(const Eigen::VectorXd& v, int g) { return v.size() ? v(g) : 0.0; }
}  // namespace

// ---------------------------------------------------------------- 4th order

FluxDecayModel::FluxDecayModel(const Case& c, const PowerFlowResult& pf)
    : MachineModel(c, c.generators) {
  const int n = num_generators();
  Eigen::VectorXcd vt, it;
  TerminalPhasors(c, pf, &vt, &it);
  equilibrium_.resize(4 * n);
  for (int g = 0; g < n; ++g) {
    const Generator& gen = generators_[g];
    source_impedance_(g) = Complex(gen.ra, gen.xd_prime);
    const Complex e = vt(g) + source_impedance_(g) * it(g);
    const double delta = std::arg(e);
    const double i_d = ToDq(it(g), delta).real();
    const double e_mag = std::abs(e);
    const double efd = e_mag + (gen.xd - gen.xd_prime) * i_d;
    exciters_.push_back(MakeFirstOrderExciter(gen.exciter));
    double efd_state = 0.0;
    v_ref_(g) = exciters_[g]->Initialize(efd, e_mag - gen.xd_prime * i_d, &efd_state);
    p_mech_(g) = (e * std::conj(it(g))).real();
    equilibrium_.segment<4>(4 * g) << delta, 0.0, e_mag, efd_state;
    first_state_.push_back(4 * g);
    for (const char* s : {"delta", "omega", "E", "Efd"}) state_names_.push_back(gen.id + "." + s);
  }
}

Eigen::VectorXcd FluxDecayModel::Emf(const Eigen::VectorXd& x) const {
  Eigen::VectorXcd e(num_generators());
  for (int g = 0; g < num_generators(); ++g) e(g) = std::polar(x(4 * g + 2), x(4 * g));
  return e;
}

Eigen::VectorXd FluxDecayModel::Derivatives(const Eigen::VectorXd& x,
                                            const Eigen::VectorXcd& current,
                                            const MachineInputs& in) const {
  Eigen::VectorXd dx(x.size());
  for (int g = 0; g < num_generators(); ++g) {
    const Generator& gen = generators_[g];
    const double delta = x(4 * g), omega = x(4 * g + 1), e = x(4 * g + 2);
    const double efd = x(4 * g + 3);
    const Complex s = std::polar(e, delta) * std::conj(current(g));
    const double i_d = s.imag() / e;
    dx(4 * g) = omega;
    dx(4 * g + 1) = SwingAcceleration(g, omega, s.real(), in);
    dx(4 * g + 2) = (efd - e - (gen.xd - gen.xd_prime) * i_d) / gen.td0_prime_s;
    exciters_[g]->Derivatives(&x(4 * g + 3), e - gen.xd_prime * i_d,
                              v_ref_(g) + InputOf(in.dv_ref, g), &dx(4 * g + 3));
  }
  return dx;
}

Eigen::VectorXd FluxDecayModel::WadcState(const Eigen::VectorXd& x) const {
  return x - equilibrium_;
}

// ---------------------------------------------------------------- 6th order

namespace {
constexpr int kSubtransientStates = 6;  // delta, omega, E'_q, E'_d, psi_1d, psi_2q

std::vector<Generator> CheckSubtransient(const Case& c) {
  for (const Generator& g : c.generators) {
    if (std::abs(g.xq_second - g.xd_second) > 1e-9 * g.xd_second) {
      throw InputError(c.source_file + ": generators." + g.id +
                       ".xq_second: the 6th-order plant needs xq_second == xd_second "
                       "(no subtransient saliency)");
    }
  }
  return c.generators;
}
}  // namespace

SubtransientModel::SubtransientModel(const Case& c, const PowerFlowResult& pf, ExciterChoice choice)
    : MachineModel(c, CheckSubtransient(c)), regulate_q_axis_(choice == ExciterChoice::kPaper) {
  const int n = num_generators();
  Eigen::VectorXcd vt, it;
  TerminalPhasors(c, pf, &vt, &it);
  int size = 0;
  for (int g = 0; g < n; ++g) {
    const Generator& gen = generators_[g];
    exciters_.push_back(choice == ExciterChoice::kPaper ? MakeFirstOrderExciter(gen.exciter)
                                                        : MakeDataExciter(gen.data_exciter));
    first_state_.push_back(size);
    size += kSubtransientStates + exciters_[g]->num_states();
  }
  equilibrium_.resize(size);
  for (int g = 0; g < n; ++g) {
    const Generator& gen = generators_[g];
    source_impedance_(g) = Complex(gen.ra, gen.xd_second);
    const double delta = std::arg(vt(g) + Complex(gen.ra, gen.xq) * it(g));
    const Complex idq = ToDq(it(g), delta), vdq = ToDq(vt(g), delta);
    const double i_d = idq.real(), i_q = idq.imag();
    const double ed1 = (gen.xq - gen.xq_prime) * i_q;
    const double psi2q = -ed1 - (gen.xq_prime - gen.xl) * i_q;
    const double eq1 = vdq.imag() + gen.ra * i_q + gen.xd_prime * i_d;
    const double psi1d = eq1 - (gen.xd_prime - gen.xl) * i_d;
    const double efd = eq1 + (gen.xd - gen.xd_prime) * i_d;
    double* xg = &equilibrium_(first_state_[g]);
    xg[0] = delta;
    xg[1] = 0.0;
    xg[2] = eq1;
    xg[3] = ed1;
    xg[4] = psi1d;
    xg[5] = psi2q;
    v_ref_(g) =
        exciters_[g]->Initialize(efd, RegulatedVoltage(vt(g), delta), xg + kSubtransientStates);
    const Fluxes f = SubtransientFluxes(g, xg);
    p_mech_(g) = f.psi_d2 * i_q - f.psi_q2 * i_d;
    for (const char* s : {"delta", "omega", "Eq1", "Ed1", "psi1d", "psi2q"}) {
      state_names_.push_back(gen.id + "." + s);
    }
    for (int k = 0; k < exciters_[g]->num_states(); ++k) {
      state_names_.push_back(gen.id + ".exc" + std::to_string(k));
    }
  }
}

double SubtransientModel::RegulatedVoltage(Complex v_terminal, double delta) const {
  return regulate_q_axis_ ? ToDq(v_terminal, delta).imag() : std::abs(v_terminal);
}

SubtransientModel::Fluxes SubtransientModel::SubtransientFluxes(int g, const double* xg) const {
  const Generator& gen = generators_[g];
  const double kd = (gen.xd_second - gen.xl) / (gen.xd_prime - gen.xl);
  const double kq = (gen.xq_second - gen.xl) / (gen.xq_prime - gen.xl);
  return {kd * xg[2] + (1.0 - kd) * xg[4], -kq * xg[3] + (1.0 - kq) * xg[5]};
}

Eigen::VectorXcd SubtransientModel::Emf(const Eigen::VectorXd& x) const {
  Eigen::VectorXcd e(num_generators());
  for (int g = 0; g < num_generators(); ++g) {
    const double* xg = &x(first_state_[g]);
    const Fluxes f = SubtransientFluxes(g, xg);
    e(g) = FromDq(Complex(-f.psi_q2, f.psi_d2), xg[0]);
  }
  return e;
}

Eigen::VectorXd SubtransientModel::Derivatives(const Eigen::VectorXd& x,
                                               const Eigen::VectorXcd& current,
                                               const MachineInputs& in) const {
  Eigen::VectorXd dx(x.size());
  for (int g = 0; g < num_generators(); ++g) {
    const Generator& gen = generators_[g];
    const double* xg = &x(first_state_[g]);
    double* dxg = &dx(first_state_[g]);
    const double delta = xg[0], omega = xg[1], eq1 = xg[2], ed1 = xg[3];
    const double psi1d = xg[4], psi2q = xg[5];
    const Complex idq = ToDq(current(g), delta);
    const double i_d = idq.real(), i_q = idq.imag();
    const Fluxes f = SubtransientFluxes(g, xg);
    const Complex e2 = FromDq(Complex(-f.psi_q2, f.psi_d2), delta);
    const double v_term = RegulatedVoltage(e2 - source_impedance_(g) * current(g), delta);
    const double v_ref = v_ref_(g) + InputOf(in.dv_ref, g);
    const double efd = exciters_[g]->FieldVoltage(xg + kSubtransientStates, v_term, v_ref);
    const double xd1l = gen.xd_prime - gen.xl, xq1l = gen.xq_prime - gen.xl;
    const double gd = (gen.xd_prime - gen.xd_second) / (xd1l * xd1l);
    const double gq = (gen.xq_prime - gen.xq_second) / (xq1l * xq1l);
    dxg[0] = omega;
    dxg[1] = SwingAcceleration(g, omega, f.psi_d2 * i_q - f.psi_q2 * i_d, in);
    dxg[2] = (-eq1 - (gen.xd - gen.xd_prime) * (i_d - gd * (psi1d + xd1l * i_d - eq1)) + efd) /
             gen.td0_prime_s;
    dxg[3] = (-ed1 + (gen.xq - gen.xq_prime) * (i_q - gq * (psi2q + xq1l * i_q + ed1))) /
             gen.tq0_prime_s;
    dxg[4] = (-psi1d + eq1 - xd1l * i_d) / gen.td0_second_s;
    dxg[5] = (-psi2q - ed1 - xq1l * i_q) / gen.tq0_second_s;
    exciters_[g]->Derivatives(xg + kSubtransientStates, v_term, v_ref, dxg + kSubtransientStates);
  }
  return dx;
}

Eigen::VectorXd SubtransientModel::WadcState(const Eigen::VectorXd& x) const {
  Eigen::VectorXd w(kWadcStatesPerGenerator * num_generators());
  for (int g = 0; g < num_generators(); ++g) {
    const double* xg = &x(first_state_[g]);
    const double* x0 = &equilibrium_(first_state_[g]);
    // E_fd of the exciters that need it is read at the voltage reference only (static
    // exciters clamp K_a (V_ref - V_TR)); the deviation is what the WADC measures.
    const double efd = exciters_[g]->FieldVoltage(xg + kSubtransientStates, 0.0, v_ref_(g));
    const double efd0 = exciters_[g]->FieldVoltage(x0 + kSubtransientStates, 0.0, v_ref_(g));
    w.segment<4>(4 * g) << xg[0] - x0[0], xg[1], xg[2] - x0[2], efd - efd0;
  }
  return w;
}

std::shared_ptr<const MachineModel> MakeMachineModel(const Case& c, const PowerFlowResult& pf,
                                                     ModelOrder order, ExciterChoice exciters) {
  if (order == ModelOrder::kFourth) {
    if (exciters != ExciterChoice::kPaper) {
      throw InputError(c.source_file + ": the 4th-order model has the paper's exciter only");
    }
    return std::make_shared<FluxDecayModel>(c, pf);
  }
  return std::make_shared<SubtransientModel>(c, pf, exciters);
}

}  // namespace wadc
