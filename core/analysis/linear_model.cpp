#include "core/analysis/linear_model.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include "core/analysis/power_flow.hpp"
#include "core/error.hpp"
#include "core/finite_difference.hpp"

namespace wadc {

std::vector<std::string> InputNames(const Case& c) {
  std::vector<std::string> names;
  for (const Generator& g : c.generators) names.push_back(g.id + ".dV");
  for (const Vsc& v : c.vscs) names.push_back(v.id + ".dP");
  return names;
}

namespace {

// The real 2n x 2m block [[Re A, Re B], [Im A, Im B]] of complex derivative blocks.
Eigen::MatrixXd RealBlock(const Eigen::MatrixXcd& d_angle, const Eigen::MatrixXcd& d_magnitude) {
  Eigen::MatrixXd m(2 * d_angle.rows(), d_angle.cols() + d_magnitude.cols());
  m << d_angle.real(), d_magnitude.real(), d_angle.imag(), d_magnitude.imag();
  return m;
}

}  // namespace

LinearModel LinearizeFluxDecay(const GridOde& grid, const Eigen::VectorXcd& vsc_power,
                               double dt_s) {
  const auto* model = dynamic_cast<const FluxDecayModel*>(&grid.model());
  if (model == nullptr) throw SolverError("LinearizeFluxDecay needs the 4th-order model");
  const int ng = model->num_generators();
  const int nv = grid.network().num_vscs();
  const Eigen::VectorXd& x0 = model->equilibrium();
  const GridSnapshot op = grid.Solve(x0, {{}, vsc_power});

  Eigen::VectorXcd v(ng + nv);
  v << op.emf, op.vsc_voltage;
  const InjectionJacobian j = PowerInjectionJacobian(grid.network().admittance(), v);
  const auto s = Eigen::seqN(0, ng);
  const auto k = Eigen::seqN(ng, nv);
  // Paper eq. (4): [dP_e; dQ_e] = H_z dz + H_y dy and [dP_v; dQ_v] = G_z dz + G_y dy with
  // z = (delta, E) and y = (theta, V) of the VSC buses. Eliminating dy gives eq. (5).
  const Eigen::MatrixXd h_z = RealBlock(j.d_angle(s, s), j.d_magnitude(s, s));
  const Eigen::MatrixXd h_y = RealBlock(j.d_angle(s, k), j.d_magnitude(s, k));
  const Eigen::MatrixXd g_z = RealBlock(j.d_angle(k, s), j.d_magnitude(k, s));
  const Eigen::MatrixXd g_y = RealBlock(j.d_angle(k, k), j.d_magnitude(k, k));
  Eigen::MatrixXd m_z = h_z, m_u = Eigen::MatrixXd::Zero(2 * ng, 2 * nv);
  if (nv > 0) {
    const auto g_y_lu = g_y.partialPivLu();
    m_z -= h_y * g_y_lu.solve(g_z);
    m_u = h_y * g_y_lu.inverse();
  }
  // Rows of m_z, m_u: dP_e (0..ng-1), dQ_e (ng..2ng-1); columns of m_z: delta, E.

  LinearModel lin;
  lin.num_generators = ng;
  lin.num_vscs = nv;
  lin.ac = Eigen::MatrixXd::Zero(4 * ng, 4 * ng);
  lin.bc = Eigen::MatrixXd::Zero(4 * ng, ng + nv);
  const double w0 = model->omega0();
  const Eigen::VectorXcd s_e = op.emf.cwiseProduct(op.source_current.conjugate());
  for (int i = 0; i < ng; ++i) {
    const Generator& gen = model->generator(i);
    const double e = std::abs(op.emf(i));
    const double q_e = s_e(i).imag();
    const double c_swing = w0 / (2.0 * gen.h_s);
    const double c_flux = (gen.xd - gen.xd_prime) / gen.td0_prime_s;
    const double c_exc = gen.exciter.ka / gen.exciter.ta_s;
    const int r = 4 * i;
    lin.ac(r, r + 1) = 1.0;
    lin.ac(r + 1, r + 1) = -c_swing * gen.d_pu / w0;
    lin.ac(r + 2, r + 2) = -1.0 / gen.td0_prime_s;
    lin.ac(r + 2, r + 3) = 1.0 / gen.td0_prime_s;
    lin.ac(r + 3, r + 3) = -1.0 / gen.exciter.ta_s;
    lin.ac(r + 3, r + 2) = -c_exc;
    for (int jg = 0; jg < ng; ++jg) {
      for (int col : {0, 1}) {  // 0: delta_j, 1: E_j
        const int state = 4 * jg + (col == 0 ? 0 : 2);
        const double dpe = m_z(i, col * ng + jg);
        double did = m_z(ng + i, col * ng + jg) / e;
        if (col == 1 && jg == i) did -= q_e / (e * e);
        lin.ac(r + 1, state) -= c_swing * dpe;
        lin.ac(r + 2, state) -= c_flux * did;
        lin.ac(r + 3, state) += c_exc * gen.xd_prime * did;
      }
    }
    lin.bc(r + 3, i) = c_exc;
    for (int kv = 0; kv < nv; ++kv) {  // dP_v enters through the VSC bus voltages
      const double did = m_u(ng + i, kv) / e;
      lin.bc(r + 1, ng + kv) = -c_swing * m_u(i, kv);
      lin.bc(r + 2, ng + kv) = -c_flux * did;
      lin.bc(r + 3, ng + kv) = c_exc * gen.xd_prime * did;
    }
  }
  lin.state_names = model->state_names();
  Discretize(lin, dt_s);
  return lin;
}

LinearModel LinearizeNumerically(const GridOde& grid, const Eigen::VectorXcd& vsc_power,
                                 double dt_s, double step) {
  const MachineModel& model = grid.model();
  const int ng = model.num_generators();
  const int nv = static_cast<int>(vsc_power.size());
  const Eigen::VectorXd x0 = model.equilibrium();
  GridInputs base{{Eigen::VectorXd::Zero(ng), Eigen::VectorXd::Zero(ng)}, vsc_power};
  LinearModel lin;
  lin.num_generators = ng;
  lin.num_vscs = nv;
  lin.ac = CentralDifferences([&](const Eigen::VectorXd& x) { return grid.Derivatives(x, base); },
                              x0, step);
  // The inputs as one vector u = [dV; dP] around zero.
  lin.bc = CentralDifferences(
      [&](const Eigen::VectorXd& u) {
        GridInputs in = base;
        in.machine.dv_ref = u.head(ng);
        in.vsc_power += u.tail(nv).cast<std::complex<double>>();
        return grid.Derivatives(x0, in);
      },
      Eigen::VectorXd::Zero(ng + nv), step);
  lin.state_names = model.state_names();
  Discretize(lin, dt_s);
  return lin;
}

void Discretize(LinearModel& m, double dt_s) {
  const int n = static_cast<int>(m.ac.rows());
  const int p = static_cast<int>(m.bc.cols());
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(n + p, n + p);
  aug.topLeftCorner(n, n) = m.ac * dt_s;
  aug.topRightCorner(n, p) = m.bc * dt_s;
  const Eigen::MatrixXd phi = aug.exp();
  m.a = phi.topLeftCorner(n, n);
  m.b = phi.topRightCorner(n, p);
  m.dt_s = dt_s;
}

Eigen::MatrixXd WadcStateMap(const MachineModel& model) {
  // WadcState is affine in x: central differences are exact.
  return CentralDifferences([&](const Eigen::VectorXd& x) { return model.WadcState(x); },
                            model.equilibrium(), 1e-6);
}

ClosedLoop CloseLoop(const LinearModel& lin, const Eigen::MatrixXd& k, const Eigen::MatrixXd& w) {
  const int m = static_cast<int>(k.rows());
  return {lin.ac - lin.bc.leftCols(m) * k * w, lin.a - lin.b.leftCols(m) * k * w};
}

LinearizedCase LinearizeCase(Case c, ModelOrder order, ExciterChoice exciters, double dt_s) {
  LinearizedCase s{std::move(c), {}, nullptr, {}};
  s.power_flow = SolvePowerFlow(s.grid);
  s.model = MakeMachineModel(s.grid, s.power_flow, order, exciters);
  const GridOde grid = MakeGridOde(s.grid, s.power_flow, s.model);
  const Eigen::VectorXcd vsc_power = NominalVscPower(s.grid);
  s.linear = order == ModelOrder::kFourth ? LinearizeFluxDecay(grid, vsc_power, dt_s)
                                          : LinearizeNumerically(grid, vsc_power, dt_s);
  s.linear.input_names = InputNames(s.grid);
  return s;
}

}  // namespace wadc
