// The type-independent half of Publisher<T> and Subscriber<T>: topic lookup,
// QoS, matching and the reader's listener live in the library; the templates
// only add the sample type.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <functional>
#include <memory>
#include <string>

#include "cgda/dds/participant.h"
#include "cgda/dds/qos.h"

namespace eprosima::fastdds::dds {
class TopicDataType;
}  // namespace eprosima::fastdds::dds

namespace cgda::dds::detail {

using Clock = std::chrono::steady_clock;
// A writer's GUID (16 bytes), as a reader sees it on each sample.
using WriterId = std::array<std::uint8_t, 16>;
using MakeType = eprosima::fastdds::dds::TopicDataType* (*)();

// Registers the type (once per participant) and finds or creates the topic;
// a topic already created with another type is a cgda::Error naming both.
struct TopicSpec {
  std::string topic;
  std::string type_name;
  MakeType make_type = nullptr;
};

class WriterBase {
 public:
  WriterBase(const WriterBase&) = delete;
  WriterBase& operator=(const WriterBase&) = delete;

  const std::string& topic() const;
  const Qos& qos() const;
  // Readers currently matched (compatible QoS, same topic and type).
  int matched() const;
  // Waits until at least `count` readers match; false on timeout.
  bool wait_for_matched(int count, std::chrono::duration<double> timeout) const;
  // Reliable writers: waits until every matched reader acknowledged every
  // sample written so far (e.g. before a process that published its last
  // sample exits); false on timeout. Best-effort writers return true.
  bool wait_for_acknowledgments(std::chrono::duration<double> timeout) const;
  // This writer's GUID as readers name it (ReaderBase::describe_writer's
  // "GUID" part), e.g. to find it in a robot side's JointState.controller.
  std::string guid() const;

 protected:
  WriterBase(const Participant& participant, const TopicSpec& spec, const Qos& qos);
  ~WriterBase();
  bool write_erased(const void* sample);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class ReaderBase {
 public:
  ReaderBase(const ReaderBase&) = delete;
  ReaderBase& operator=(const ReaderBase&) = delete;

  const std::string& topic() const;
  const Qos& qos() const;
  int matched() const;  // writers currently matched
  bool wait_for_matched(int count, std::chrono::duration<double> timeout) const;
  // Samples received so far.
  std::uint64_t received() const;
  // Waits until more than `seen` samples were received; returns the count
  // (== seen on timeout).
  std::uint64_t wait_for_sample(std::uint64_t seen, std::chrono::duration<double> timeout) const;
  // Samples the typed reader refused as malformed (not counted by received()).
  std::uint64_t rejected() const;

  // One writer (Qos::one_writer). The reader pins the first writer matched
  // (or, when none is pinned, the first that sends) and takes samples from
  // it alone. Pinning, not EXCLUSIVE_OWNERSHIP: it works with any peer (a
  // writer of another tool or vendor with the default SHARED ownership
  // would not even match an exclusive reader, and no error could name it).
  // Another writer that matches or sends while the pinned one is there is a
  // writer conflict; its samples are dropped. The pin is released when the
  // pinned writer goes away (unmatched) or loses its liveliness (its lease,
  // Qos::liveliness_lease_s), so that a restarted peer is taken again.
  std::optional<WriterId> pinned_writer() const;
  std::uint64_t writer_conflicts() const;  // cumulative
  // The latest conflict, worded: the topic and both writers (GUID and
  // participant name from discovery); empty when none.
  std::string writer_conflict() const;
  // Throws a cgda::Error with writer_conflict() once there was a conflict.
  void require_one_writer() const;
  std::uint64_t foreign_samples() const;  // samples of other writers dropped
  // Times the pinned writer went away or lost its liveliness (cumulative),
  // and the latest one, worded (the topic, the writer, how).
  std::uint64_t writers_lost() const;
  std::string writer_lost() const;
  // Writers on the topic whose QoS this reader cannot take, so they never
  // match (cumulative), and the latest, worded (the topic, the policy and
  // what this reader asks for).
  std::uint64_t incompatible_writers() const;
  std::string incompatible_writer() const;
  // "GUID (participant 'NAME')", the name when discovery gave one.
  std::string describe_writer(const WriterId& writer) const;

 protected:
  // `scratch` is a T the listener takes samples into; `deliver` is called
  // for each valid sample, one at a time, from a DDS thread, with the
  // arrival time (steady clock) and the writer; it returns false for a
  // sample it refused (malformed), which received() does not count.
  using Deliver = std::function<bool(const void* scratch, Clock::time_point arrival, const WriterId& writer)>;
  ReaderBase(const Participant& participant, const TopicSpec& spec, const Qos& qos);
  ~ReaderBase();
  // Creates the DataReader: call at the end of the derived constructor, so
  // that no sample arrives before the derived members exist.
  void start(void* scratch, Deliver deliver);
  // Deletes the DataReader after any delivery in progress: call first thing
  // in the derived destructor.
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cgda::dds::detail
