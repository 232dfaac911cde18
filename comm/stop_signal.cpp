#include "comm/stop_signal.hpp"

#include <semaphore.h>
#include <fastdds/dds/core/condition/GuardCondition.hpp>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <mutex>
#include <thread>

namespace wadc::comm {
namespace {

std::atomic<bool> stop_requested{false};
// Posted by the handler: sem_post is async-signal-safe, triggering a Fast DDS condition
// (a mutex, the waiting WaitSets) is not. A thread of its own triggers it.
sem_t stop_posted;

extern "C" void OnStopSignal(int) {
  stop_requested.store(true);
  sem_post(&stop_posted);
}

void TriggerOnStop() {
  while (sem_wait(&stop_posted) != 0 && errno == EINTR) {
  }
  StopCondition().set_trigger_value(true);
}

}  // namespace

eprosima::fastdds::dds::GuardCondition& StopCondition() {
  // Never destroyed: WaitSets of static objects may outlive any static of this file.
  static auto* condition = new eprosima::fastdds::dds::GuardCondition();
  return *condition;
}

void InstallStopHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    sem_init(&stop_posted, 0, 0);
    std::thread(TriggerOnStop).detach();
    struct sigaction action {};
    action.sa_handler = OnStopSignal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
  });
}

bool StopRequested() { return stop_requested.load(); }

}  // namespace wadc::comm
