// trainer SCENARIO --out RUN [--workers N] | --resume RUN: trains one WADC design (as
// `wadc train`); trainer worker SCENARIO --name NAME: one of its rollout workers over DDS.
#include "process/run_app.hpp"
#include "trainer/train_command.hpp"

int main(int argc, char** argv) {
  CLI::App app{"trainer: SGDmax training of a risk-constrained WADC design"};
  wadc::trainer::ConfigureTrain(&app);
  wadc::trainer::ConfigureRolloutWorker(
      app.add_subcommand("worker", "answer a trainer's rollout requests over DDS"));
  return wadc::process::RunApp(app, argc, argv);
}
