// pmu_gateway SCENARIO [--port P --format float|int16]: a run's PMU frames as IEEE
// C37.118.2 over TCP (docs/c37118.md). The streams are the scenario's c37118 section, or
// the one --port names; `wadc launch` starts it where the scenario has that section.
#include "core/error.hpp"
#include "pmu_gateway/gateway.hpp"
#include "process/process_options.hpp"
#include "process/run_app.hpp"

int main(int argc, char** argv) {
  CLI::App app{"pmu_gateway: a wadc-dds run's PMU frames as IEEE C37.118.2 over TCP"};
  wadc::process::ProcessOptions options;
  wadc::process::AddProcessOptions(app, &options);
  wadc::C37118Stream by_hand;
  std::string format = "float";
  auto* port = app.add_option("--port", by_hand.port,
                              "serve one stream on this TCP port "
                              "(instead of the scenario's c37118.streams)")
                   ->check(CLI::Range(1, 65535));
  app.add_option("--format", format, "its number format")->check(CLI::IsMember({"float", "int16"}));
  app.add_option("--idcode", by_hand.idcode, "its IDCODE")->check(CLI::Range(1, 999));
  app.callback([&] {
    wadc::Scenario s = wadc::process::LoadProcessScenario(options);
    if (*port) {
      by_hand.integer = format == "int16";
      s.c37118.streams = {by_hand};
    } else if (!s.has_c37118) {
      throw wadc::InputError(s.file + ": no c37118 section and no --port: no stream to serve");
    }
    wadc::gateway::Gateway gateway(s);
    gateway.Serve();
    gateway.Finish(options.run_dir);
    wadc::process::BoundTeardown("pmu_gateway", std::chrono::seconds(10));
  });
  return wadc::process::RunApp(app, argc, argv);
}
