// SIGINT, SIGTERM, SIGHUP (a closed terminal), SIGQUIT, SIGUSR1 and SIGALRM
// as an orderly stop (docs/cli.md, "Stopping a run"), so that none of the
// signals a terminal, a job control or a timer sends by default kills the
// run without its record: all are blocked in every thread (before any thread is made, so that the
// DDS threads inherit the mask) and taken by one thread of their own with
// sigwait(2), which runs ordinary code, unlike a signal handler: it calls
// the stop callback (cgda-host: Host::request_stop, which holds the robot).
// The main thread finishes the record and exits 128 + the signal's number.
// A second signal while the first is being handled exits at once
// (_exit(128 + N)): the way out when the orderly stop hangs.
#pragma once

#include <pthread.h>
#include <signal.h>
#include <string.h>
#include <unistd.h>

#include <atomic>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <utility>

namespace cgda::cli {

class SignalStop {
 public:
  // The signals taken, in the order name() knows them.
  static constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1, SIGALRM};

  // Blocks kSignals in this thread (and so in every thread made after) and
  // starts the watching thread. `tool` and `stopping` make the line said on
  // the first signal: "TOOL: SIGINT: STOPPING".
  explicit SignalStop(std::string tool = "cgda-host",
                      std::string stopping = "stopping (holding the robot, writing the record; send it again to exit "
                                             "at once)")
      : tool_(std::move(tool)), stopping_(std::move(stopping)) {
    sigemptyset(&set_);
    for (const int s : kSignals) sigaddset(&set_, s);
    pthread_sigmask(SIG_BLOCK, &set_, nullptr);
    thread_ = std::thread([this] { watch(); });
  }
  // Ends the watching thread: it is woken with a SIGTERM sent to it alone
  // (pthread_kill), which it takes as the order to quit.
  ~SignalStop() {
    {
      std::lock_guard lock(mutex_);
      on_stop_ = nullptr;
      quitting_ = true;
    }
    pthread_kill(thread_.native_handle(), SIGTERM);
    thread_.join();
  }
  SignalStop(const SignalStop&) = delete;
  SignalStop& operator=(const SignalStop&) = delete;

  // What a signal does from now on (called in the watching thread, with
  // the signal's name: "SIGINT"); nullptr: only remembered. A signal that
  // came before is passed on at once.
  void on_stop(std::function<void(const std::string&)> callback) {
    std::lock_guard lock(mutex_);
    on_stop_ = std::move(callback);
    if (on_stop_ && signal_.load() != 0) on_stop_(name(signal_.load()));
  }
  // The first signal taken, 0 if none.
  int signal() const { return signal_.load(); }

  static std::string name(int signal) {
    switch (signal) {
      case SIGINT: return "SIGINT";
      case SIGTERM: return "SIGTERM";
      case SIGHUP: return "SIGHUP";
      case SIGQUIT: return "SIGQUIT";
      case SIGUSR1: return "SIGUSR1";
      case SIGALRM: return "SIGALRM";
      default: return "signal " + std::to_string(signal);
    }
  }

 private:
  void watch() {
    for (;;) {
      int taken = 0;
      if (sigwait(&set_, &taken) != 0) continue;
      std::lock_guard lock(mutex_);
      if (quitting_) return;
      if (signal_.load() != 0) {
        // Only async-signal-safe calls from here on: the main thread may be
        // anywhere.
        const std::string text = tool_ + ": " + name(taken) + " again: exiting at once\n";
        [[maybe_unused]] const ssize_t ignored = ::write(STDERR_FILENO, text.data(), text.size());
        ::_exit(128 + taken);
      }
      signal_.store(taken);
      const std::string text = tool_ + ": " + name(taken) + ": " + stopping_ + "\n";
      [[maybe_unused]] const ssize_t ignored = ::write(STDERR_FILENO, text.data(), text.size());
      if (on_stop_) on_stop_(name(taken));
    }
  }

  std::string tool_;
  std::string stopping_;
  sigset_t set_{};
  std::thread thread_;
  std::mutex mutex_;
  std::function<void(const std::string&)> on_stop_;
  bool quitting_ = false;
  std::atomic<int> signal_{0};
};

}  // namespace cgda::cli
