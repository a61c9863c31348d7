// The type-independent half of Publisher<T> and Subscriber<T>: topic lookup,
// QoS, matching and the reader's listener live in the library; the templates
// only add the sample type.
#pragma once

#include <chrono>
#include <cstdint>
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

 protected:
  // `scratch` is a T the listener takes samples into; `deliver` is called
  // for each valid sample, one at a time, from a DDS thread, with the
  // arrival time (steady clock).
  using Deliver = std::function<void(const void* scratch, Clock::time_point arrival)>;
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
