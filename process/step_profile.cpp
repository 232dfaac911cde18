#include "process/step_profile.hpp"

#include <fmt/format.h>

#include "core/percentile.hpp"

namespace wadc::process {
namespace {

// Arrival times kept per input: a bounded report (2 minutes of 10 ms steps).
constexpr std::size_t kMaxArrivals = 12000;

double Ms(StepProfile::Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

}  // namespace

double UnixSeconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

StepProfile::StepProfile(std::vector<std::string> phases)
    : names_(std::move(phases)), spent_(names_.size(), Clock::duration::zero()), since_(Clock::now()) {}

void StepProfile::Switch(int phase) {
  const Clock::time_point now = Clock::now();
  if (steps_ > 0) spent_[phase_] += now - since_;
  since_ = now;
  phase_ = phase;
}

void StepProfile::BeginStep(long step) {
  const Clock::time_point now = Clock::now();
  if (steps_ == 0) since_ = now;  // what came before the first step is start-up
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
    arrivals[source] = {{"p50", Percentile(ms, 0.5)}, {"p99", Percentile(ms, 0.99)},
                        {"max", Percentile(ms, 1.0)}};
  }
  return {{"steps", steps_}, {"ms_per_step", per_step}, {"arrival_ms", arrivals}};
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
