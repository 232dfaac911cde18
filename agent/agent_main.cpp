#include "agent/agent.hpp"
#include "process/process_options.hpp"
#include "process/run_app.hpp"

namespace wadc::agent {

int AgentMain(CLI::App& app, int argc, char** argv,
              const std::function<process::AgentSpec(const Scenario&)>& role) {
  process::ProcessOptions options;
  process::AddProcessOptions(app, &options);
  app.callback([&] {
    const Scenario s = process::LoadProcessScenario(options);
    const process::AgentSpec spec = role(s);
    process::ApplyScheduling(s.launch, spec.name);
    Agent agent(s, spec);
    agent.Serve();
    agent.Finish(options.run_dir);
    process::BoundTeardown(spec.name, std::chrono::seconds(10));
  });
  return process::RunApp(app, argc, argv);
}

}  // namespace wadc::agent
