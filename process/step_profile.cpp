#include "process/step_profile.hpp"

#include <fmt/format.h>
#include <sys/resource.h>

#include "core/percentile.hpp"

namespace wadc::process {
namespace {

// Arrival times kept per input: a bounded report (2 minutes of 10 ms steps).
constexpr std::size_t kMaxArrivals = 12000;

double Ms(StepProfile::Clock::duration d) {
  return std::chrono::duration<double, std::milli>(d).count();
}

double PerSpan(long count, double spans) { return static_cast<double>(count) / spans; }

}  // namespace

double UnixSeconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

StepProfile::StepProfile(std::vector<std::string> phases)
    : names_(std::move(phases)),
      spent_(names_.size(), Clock::duration::zero()),
      since_(Clock::now()) {}

void StepProfile::Switch(int phase) {
  const Clock::time_point now = Clock::now();
  if (steps_ > 0) spent_[phase_] += now - since_;
  since_ = now;
  phase_ = phase;
}

StepProfile::Usage StepProfile::ProcessUsage() {
  rusage r{};
  getrusage(RUSAGE_SELF, &r);
  const auto seconds = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
  };
  return {seconds(r.ru_utime) + seconds(r.ru_stime), r.ru_nvcsw, r.ru_nivcsw};
}

void StepProfile::BeginStep(long step) {
  const Clock::time_point now = Clock::now();
  if (steps_ == 0) since_ = now;  // what came before the first step is start-up
  (steps_ == 0 ? first_step_usage_ : last_step_usage_) = ProcessUsage();
  ++steps_;
  step_ = step;
  step_began_ = now;
}

void StepProfile::Arrived(const std::string& source, long step) {
  std::vector<double>& ms = arrival_ms_[source];
  if (ms.size() >= kMaxArrivals || steps_ == 0) return;
  ms.push_back(step > step_ ? 0.0 : Ms(Clock::now() - step_began_));
}

nlohmann::json StepProfile::Json() const {
  nlohmann::json per_step = nlohmann::json::object();
  std::vector<Clock::duration> spent = spent_;
  if (steps_ > 0) spent[phase_] += Clock::now() - since_;
  for (std::size_t k = 0; k < names_.size(); ++k) {
    per_step[names_[k]] = steps_ > 0 ? Ms(spent[k]) / static_cast<double>(steps_) : 0.0;
  }
  nlohmann::json arrivals = nlohmann::json::object();
  for (const auto& [source, ms] : arrival_ms_) {
    if (ms.empty()) continue;
    arrivals[source] = {
        {"p50", Percentile(ms, 0.5)}, {"p99", Percentile(ms, 0.99)}, {"max", Percentile(ms, 1.0)}};
  }
  const double spans = steps_ > 1 ? static_cast<double>(steps_ - 1) : 1.0;
  const Usage& a = first_step_usage_;
  const Usage& b = steps_ > 1 ? last_step_usage_ : first_step_usage_;
  return {{"steps", steps_},
          {"ms_per_step", per_step},
          {"arrival_ms", arrivals},
          {"cpu_ms_per_step", 1e3 * (b.cpu_s - a.cpu_s) / spans},
          {"context_switches_per_step",
           {{"voluntary", PerSpan(b.voluntary_switches - a.voluntary_switches, spans)},
            {"involuntary", PerSpan(b.involuntary_switches - a.involuntary_switches, spans)}}}};
}

std::string ProfileLine(const nlohmann::json& profile) {
  std::string line;
  for (const auto& [phase, ms] : profile.at("ms_per_step").items()) {
    line += fmt::format("{}{} {:.3f}", line.empty() ? "" : ", ", phase, ms.get<double>());
  }
  std::string last;
  double last_p50 = -1.0;
  for (const auto& [source, a] : profile.at("arrival_ms").items()) {
    if (a.at("p50").get<double>() > last_p50) {
      last_p50 = a.at("p50").get<double>();
      last = source;
    }
  }
  line += " ms a step";
  if (!last.empty()) line += fmt::format(" (last in: {}, p50 {:.3f} ms)", last, last_p50);
  return line;
}

}  // namespace wadc::process
