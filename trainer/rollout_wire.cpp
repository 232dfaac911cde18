#include "trainer/rollout_wire.hpp"

#include "core/error.hpp"
#include "core/io/file_fingerprint.hpp"

namespace wadc::trainer {

std::string TrainingFingerprint(const TrainingScenario& s) {
  return FileFnv1a64({s.file, s.case_file});
}

void WriteStatus(comm::StatusWriter& writer, const std::string& name, msg::ProcessRole role,
                 msg::AgentState state, const std::string& message) {
  msg::AgentStatus st;
  st.agent(name);
  st.role(role);
  st.state(state);
  st.message(message);
  writer.Write(st);
}

msg::TrainingSetup SetupMessage(const TrainingScenario& s, const PerturbationStatistics& stats) {
  msg::TrainingSetup m;
  m.trainer(kTrainerName);
  m.scenario_fnv1a64(TrainingFingerprint(s));
  m.states(static_cast<std::uint16_t>(stats.mean.size()));
  m.xi_mean(std::vector<double>(stats.mean.data(), stats.mean.data() + stats.mean.size()));
  m.xi_w(std::vector<double>(stats.w.data(), stats.w.data() + stats.w.size()));
  m.xi_m3(std::vector<double>(stats.m3.data(), stats.m3.data() + stats.m3.size()));
  m.xi_m4(stats.m4);
  return m;
}

PerturbationStatistics StatisticsOf(const msg::TrainingSetup& m) {
  const Eigen::Index n = m.states();
  if (static_cast<Eigen::Index>(m.xi_mean().size()) != n ||
      static_cast<Eigen::Index>(m.xi_w().size()) != n * n ||
      static_cast<Eigen::Index>(m.xi_m3().size()) != n) {
    throw InputError("wadc/train/setup: statistics of inconsistent sizes for " + std::to_string(n) +
                     " states");
  }
  PerturbationStatistics s;
  s.mean = Eigen::Map<const Eigen::VectorXd>(m.xi_mean().data(), n);
  s.w = Eigen::Map<const Eigen::MatrixXd>(m.xi_w().data(), n, n);
  s.m3 = Eigen::Map<const Eigen::VectorXd>(m.xi_m3().data(), n);
  s.m4 = m.xi_m4();
  return s;
}

msg::RolloutResult ResultMessage(std::uint64_t request, const std::string& worker,
                                 const Evaluation& e) {
  msg::RolloutResult r;
  r.request(request);
  r.worker(worker);
  r.state_cost(e.cost.state_cost);
  r.input_cost(e.cost.input_cost);
  r.risk_form(e.cost.risk_form);
  r.diverged(e.cost.diverged);
  r.risk(e.risk);
  r.lambda(e.lagrangian.lambda);
  r.lagrangian(e.lagrangian.value);
  return r;
}

Evaluation EvaluationOf(const msg::RolloutResult& r) {
  Evaluation e;
  e.cost.state_cost = r.state_cost();
  e.cost.input_cost = r.input_cost();
  e.cost.risk_form = r.risk_form();
  e.cost.diverged = r.diverged();
  e.risk = r.risk();
  e.lagrangian.lambda = r.lambda();
  e.lagrangian.value = r.lagrangian();
  return e;
}

}  // namespace wadc::trainer
