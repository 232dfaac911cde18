// pmu_gateway SCENARIO [--port P --format float|int16]: a run's PMU frames as IEEE
// C37.118.2 over TCP (docs/c37118.md); with --connect HOST:PORT the other way, a stream
// read and published as PMU frames. The streams are the scenario's c37118 section, or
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
  std::string connect;
  app.add_option("--connect", connect,
                 "HOST:PORT: read the C37.118.2 stream there and publish it as PMU frames");
  app.callback([&] {
    wadc::Scenario s = wadc::process::LoadProcessScenario(options);
    if (!connect.empty()) {
      const auto colon = connect.rfind(':');
      wadc::gateway::Upstream upstream;
      upstream.host = connect.substr(0, colon);
      const std::string port_text = colon == std::string::npos ? "" : connect.substr(colon + 1);
      if (port_text.empty() || port_text.size() > 5 ||
          port_text.find_first_not_of("0123456789") != std::string::npos ||
          std::stoi(port_text) < 1 || std::stoi(port_text) > 65535) {
        throw wadc::InputError("--connect " + connect + ": expected HOST:PORT, port 1-65535");
      }
      upstream.port = std::stoi(port_text);
      upstream.idcode = static_cast<std::uint16_t>(by_hand.idcode);
      wadc::gateway::PublishStream(s, upstream, options.run_dir);
      wadc::process::BoundTeardown("pmu_gateway", std::chrono::seconds(10));
      return;
    }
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
