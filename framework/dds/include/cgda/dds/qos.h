// Quality of service of one topic, in the shapes the project uses
// (docs/topics.md): commands must arrive, and their writer must be alive;
// sensor streams only matter fresh; progress and the action model must reach
// a tool that joins late.
#pragma once

namespace cgda::dds {

// The liveliness lease of a command writer [s] (docs/dds.md "The robot-side
// contract"): AUTOMATIC liveliness, asserted by the writer's participant
// every kCommandLease_s / 3 whether it writes or not, so a host that is
// computing stays alive and a killed one is noticed within the lease.
inline constexpr double kCommandLease_s = 0.15;

struct Qos {
  bool reliable = false;         // reliable (resent until acknowledged) or best-effort
  bool transient_local = false;  // the writer keeps its last `depth` samples for late joiners
  int depth = 1;                 // keep-last history depth, >= 1
  // AUTOMATIC liveliness lease [s] a writer offers and a reader requests
  // (a reader matches writers offering this or shorter); 0: infinite (the
  // DDS default, nothing is ever noticed).
  double liveliness_lease_s = 0;
  // Readers only: take samples from one writer, the first matched (or the
  // first to send, after that one went away); every other writer's samples
  // are dropped and counted, and its presence is a writer conflict (see
  // detail::ReaderBase). Writers ignore it.
  bool one_writer = false;

  // Reliable, volatile, keep-last 10, AUTOMATIC liveliness kCommandLease_s: joint commands.
  static Qos command() { return {true, false, 10, kCommandLease_s}; }
  // Best-effort, volatile, keep-last 1: joint states, wrench, images, features.
  static Qos sensor() { return {false, false, 1}; }
  // Reliable, transient-local, keep-last `depth`: progress, run summary, action model.
  static Qos latched(int depth = 1) { return {true, true, depth}; }
  // Reliable, volatile, keep-last 10, no liveliness: the e-stop, which any
  // (permitted) writer may send, alive or not afterwards.
  static Qos estop() { return {true, false, 10}; }

  // This QoS, reading from one writer only.
  Qos from_one_writer() const {
    Qos q = *this;
    q.one_writer = true;
    return q;
  }

  bool operator==(const Qos&) const = default;
};

}  // namespace cgda::dds
