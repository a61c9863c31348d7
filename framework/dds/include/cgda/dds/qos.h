// Quality of service of one topic, in the three shapes the project uses
// (docs/topics.md): commands must arrive; sensor streams only matter fresh;
// progress and the action model must reach a tool that joins late.
#pragma once

namespace cgda::dds {

struct Qos {
  bool reliable = false;         // reliable (resent until acknowledged) or best-effort
  bool transient_local = false;  // the writer keeps its last `depth` samples for late joiners
  int depth = 1;                 // keep-last history depth, >= 1

  // Reliable, volatile, keep-last 10: joint commands.
  static Qos command() { return {true, false, 10}; }
  // Best-effort, volatile, keep-last 1: joint states, wrench, images, features.
  static Qos sensor() { return {false, false, 1}; }
  // Reliable, transient-local, keep-last `depth`: progress, run summary, action model.
  static Qos latched(int depth = 1) { return {true, true, depth}; }

  bool operator==(const Qos&) const = default;
};

}  // namespace cgda::dds
