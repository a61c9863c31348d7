#include "cgda/dds/detail/endpoint.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <sstream>

#include <fmt/format.h>
#include <fastdds/dds/core/status/LivelinessChangedStatus.hpp>
#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/rtps/common/InstanceHandle.h>

#include "cgda/error.h"
#include "participant_impl.h"

namespace cgda::dds::detail {

namespace fdds = eprosima::fastdds::dds;

namespace {

void check_qos(const Qos& qos, const std::string& topic) {
  require(qos.depth >= 1, "DDS topic '" + topic + "': QoS depth must be >= 1, found " + std::to_string(qos.depth));
  require(qos.liveliness_lease_s == 0 || (qos.liveliness_lease_s >= 0.01 && qos.liveliness_lease_s <= 3600),
          "DDS topic '" + topic + "': liveliness lease must be 0 (infinite) or 0.01..3600 s, found " +
              std::to_string(qos.liveliness_lease_s));
}

template <class EntityQos>
void apply(const Qos& qos, EntityQos& out) {
  out.reliability().kind = qos.reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  out.durability().kind = qos.transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  out.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  out.history().depth = qos.depth;
  // Unbounded types (sequences): samples are sized as they come.
  out.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  if (qos.liveliness_lease_s > 0) {
    // AUTOMATIC: the participant asserts it (every third of the lease, well
    // under the 0.7 of the lease Fast DDS advises), independent of writes.
    out.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
    out.liveliness().lease_duration = eprosima::fastrtps::Duration_t(qos.liveliness_lease_s);
    out.liveliness().announcement_period = eprosima::fastrtps::Duration_t(qos.liveliness_lease_s / 3);
  }
}

WriterId writer_id(const fdds::InstanceHandle_t& handle) {
  WriterId out{};
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = handle.value[i];
  return out;
}

std::string guid_text(const WriterId& id) {
  // As Fast DDS prints a GUID: prefix|entity id.
  const std::span<const std::uint8_t> bytes(id);
  return dotted_hex(bytes.first(12)) + "|" + dotted_hex(bytes.subspan(12));
}

// Matched-count bookkeeping shared by both endpoint kinds.
class Matching {
 public:
  void update(int current) {
    {
      std::lock_guard lock(mutex_);
      count_ = current;
    }
    changed_.notify_all();
  }
  int count() const {
    std::lock_guard lock(mutex_);
    return count_;
  }
  bool wait_for(int wanted, std::chrono::duration<double> timeout) const {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return count_ >= wanted; });
  }

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  int count_ = 0;
};

}  // namespace

// ---------------------------------------------------------------- writer

struct WriterBase::Impl : fdds::DataWriterListener {
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& info) override {
    matching.update(info.current_count);
  }

  std::shared_ptr<Participant::Impl> participant;
  std::string topic_name;
  Qos qos;
  Matching matching;
  fdds::Publisher* publisher = nullptr;
  fdds::DataWriter* writer = nullptr;
};

WriterBase::WriterBase(const Participant& participant, const TopicSpec& spec, const Qos& qos)
    : impl_(std::make_unique<Impl>()) {
  check_qos(qos, spec.topic);
  impl_->participant = participant.impl();
  impl_->topic_name = spec.topic;
  impl_->qos = qos;
  auto* native = impl_->participant->participant;
  fdds::Topic* topic = impl_->participant->topic(spec);
  impl_->publisher = native->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  require(impl_->publisher != nullptr, "DDS topic '" + spec.topic + "': could not create a publisher");
  fdds::DataWriterQos writer_qos = fdds::DATAWRITER_QOS_DEFAULT;
  apply(qos, writer_qos);
  impl_->writer = impl_->publisher->create_datawriter(topic, writer_qos, impl_.get(),
                                                      fdds::StatusMask::publication_matched());
  if (impl_->writer == nullptr) {
    native->delete_publisher(impl_->publisher);
    throw Error("DDS topic '" + spec.topic + "': could not create a writer of type '" + spec.type_name + "'");
  }
}

WriterBase::~WriterBase() {
  if (!impl_) return;
  impl_->publisher->delete_datawriter(impl_->writer);
  impl_->participant->participant->delete_publisher(impl_->publisher);
}

const std::string& WriterBase::topic() const { return impl_->topic_name; }
const Qos& WriterBase::qos() const { return impl_->qos; }
int WriterBase::matched() const { return impl_->matching.count(); }
bool WriterBase::wait_for_matched(int count, std::chrono::duration<double> timeout) const {
  return impl_->matching.wait_for(count, timeout);
}

bool WriterBase::wait_for_acknowledgments(std::chrono::duration<double> timeout) const {
  const eprosima::fastrtps::Duration_t max_wait(std::max(0.0, timeout.count()));
  return impl_->writer->wait_for_acknowledgments(max_wait) == ReturnCode_t::RETCODE_OK;
}

std::string WriterBase::guid() const {
  const auto native = impl_->writer->guid();
  WriterId id{};
  std::copy(std::begin(native.guidPrefix.value), std::end(native.guidPrefix.value), id.begin());
  std::copy(std::begin(native.entityId.value), std::end(native.entityId.value), id.begin() + 12);
  return guid_text(id);
}

bool WriterBase::write_erased(const void* sample) {
  // Fast DDS takes a non-const pointer but does not modify the sample.
  return impl_->writer->write(const_cast<void*>(sample));
}

// ---------------------------------------------------------------- reader

struct ReaderBase::Impl : fdds::DataReaderListener {
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& info) override {
    matching.update(info.current_count);
    if (!qos.one_writer) return;
    const WriterId writer = writer_id(info.last_publication_handle);
    std::lock_guard lock(pin_mutex);
    if (info.current_count_change > 0) {
      if (!pinned) pinned = writer;
      else if (*pinned != writer) conflict(writer, "matched");
    } else if (info.current_count_change < 0 && pinned == writer) {
      lost(writer, "went away");
    }
  }

  void on_liveliness_changed(fdds::DataReader*, const eprosima::fastrtps::LivelinessChangedStatus& status) override {
    if (!qos.one_writer || status.not_alive_count_change <= 0) return;
    const WriterId writer = writer_id(status.last_publication_handle);
    std::lock_guard lock(pin_mutex);
    if (pinned == writer)
      lost(writer, fmt::format("lost its liveliness (lease {} s)", qos.liveliness_lease_s));
  }

  // A writer on the topic that cannot match (e.g. a ROS 2 publisher with
  // the default infinite liveliness where this reader asks for a lease):
  // without this it would be silence, with no error to name it.
  void on_requested_incompatible_qos(fdds::DataReader*, const fdds::RequestedIncompatibleQosStatus& status) override {
    if (status.total_count_change <= 0) return;
    std::lock_guard lock(pin_mutex);
    incompatible += static_cast<std::uint64_t>(status.total_count_change);
    incompatible_text = fmt::format("DDS topic '{}': a writer offers a {} that this reader cannot take (it asks for {})",
                                    topic_name, policy_name(status.last_policy_id), asked_for(status.last_policy_id));
  }
  std::string asked_for(fdds::QosPolicyId_t policy) const {
    switch (policy) {
      case fdds::LIVELINESS_QOS_POLICY_ID:
        return qos.liveliness_lease_s > 0 ? fmt::format("AUTOMATIC liveliness with a lease of {} s or less", qos.liveliness_lease_s)
                                          : "AUTOMATIC liveliness";
      case fdds::RELIABILITY_QOS_POLICY_ID: return qos.reliable ? "reliable" : "best effort";
      case fdds::DURABILITY_QOS_POLICY_ID: return qos.transient_local ? "transient local" : "volatile";
      default: return "this reader's QoS";
    }
  }
  static std::string policy_name(fdds::QosPolicyId_t policy) {
    switch (policy) {
      case fdds::LIVELINESS_QOS_POLICY_ID: return "liveliness";
      case fdds::RELIABILITY_QOS_POLICY_ID: return "reliability";
      case fdds::DURABILITY_QOS_POLICY_ID: return "durability";
      case fdds::OWNERSHIP_QOS_POLICY_ID: return "ownership";
      case fdds::DEADLINE_QOS_POLICY_ID: return "deadline";
      default: return fmt::format("QoS policy (id {})", static_cast<int>(policy));
    }
  }

  void on_data_available(fdds::DataReader* from) override {
    std::lock_guard delivering(deliver_mutex);
    if (closing) return;
    fdds::SampleInfo info;
    while (from->take_next_sample(scratch, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;  // disposal / unregistration notices carry no data
      const WriterId writer = writer_id(info.publication_handle);
      if (qos.one_writer) {
        std::lock_guard lock(pin_mutex);
        if (!pinned) pinned = writer;
        if (*pinned != writer) {
          ++foreign;
          if (writer != last_foreign) conflict(writer, "sent a sample");
          continue;
        }
      }
      const bool accepted = deliver(scratch, Clock::now(), writer);
      {
        std::lock_guard lock(count_mutex);
        ++(accepted ? count : refused);
      }
      if (accepted) arrived.notify_all();
    }
  }

  // Under pin_mutex.
  void conflict(const WriterId& other, const char* how) {
    last_foreign = other;
    ++conflicts;
    conflict_text = fmt::format("DDS topic '{}': a second writer {} {} while the stream is taken from {}; "
                                "one writer per stream (its samples are dropped)",
                                topic_name, describe(other), how, describe(*pinned));
  }
  void lost(const WriterId& writer, const std::string& how) {
    ++losses;
    lost_text = fmt::format("DDS topic '{}': writer {} {}", topic_name, describe(writer), how);
    pinned.reset();
  }
  std::string describe(const WriterId& writer) const {
    ParticipantNames::Prefix prefix{};
    std::copy(writer.begin(), writer.begin() + prefix.size(), prefix.begin());
    const std::string name = participant->names.find(prefix);
    return name.empty() ? guid_text(writer) : fmt::format("{} (participant '{}')", guid_text(writer), name);
  }

  std::shared_ptr<Participant::Impl> participant;
  std::string topic_name;
  Qos qos;
  Matching matching;
  fdds::Subscriber* subscriber = nullptr;
  fdds::DataReader* reader = nullptr;
  fdds::Topic* topic = nullptr;
  std::string type_name;

  std::mutex deliver_mutex;  // one delivery at a time; stop() waits for the current one
  bool closing = false;
  void* scratch = nullptr;
  Deliver deliver;

  mutable std::mutex count_mutex;
  mutable std::condition_variable arrived;
  std::uint64_t count = 0;
  std::uint64_t refused = 0;

  mutable std::mutex pin_mutex;  // the one-writer state (DDS threads and queries)
  std::optional<WriterId> pinned;
  std::optional<WriterId> last_foreign;  // one conflict per foreign writer in a row, not one per sample
  std::uint64_t conflicts = 0, foreign = 0, losses = 0, incompatible = 0;
  std::string conflict_text, lost_text, incompatible_text;
};

ReaderBase::ReaderBase(const Participant& participant, const TopicSpec& spec, const Qos& qos)
    : impl_(std::make_unique<Impl>()) {
  check_qos(qos, spec.topic);
  impl_->participant = participant.impl();
  impl_->topic_name = spec.topic;
  impl_->type_name = spec.type_name;
  impl_->qos = qos;
  impl_->topic = impl_->participant->topic(spec);
  impl_->subscriber = impl_->participant->participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  require(impl_->subscriber != nullptr, "DDS topic '" + spec.topic + "': could not create a subscriber");
}

void ReaderBase::start(void* scratch, Deliver deliver) {
  impl_->scratch = scratch;
  impl_->deliver = std::move(deliver);
  fdds::DataReaderQos reader_qos = fdds::DATAREADER_QOS_DEFAULT;
  apply(impl_->qos, reader_qos);
  impl_->reader = impl_->subscriber->create_datareader(
      impl_->topic, reader_qos, impl_.get(),
      fdds::StatusMask::data_available() << fdds::StatusMask::subscription_matched()
                                         << fdds::StatusMask::liveliness_changed()
                                         << fdds::StatusMask::requested_incompatible_qos());
  if (impl_->reader == nullptr) {
    impl_->participant->participant->delete_subscriber(impl_->subscriber);
    impl_->subscriber = nullptr;
    throw Error("DDS topic '" + impl_->topic_name + "': could not create a reader of type '" + impl_->type_name +
                "'");
  }
}

void ReaderBase::stop() {
  if (!impl_ || impl_->subscriber == nullptr) return;
  {
    std::lock_guard delivering(impl_->deliver_mutex);
    impl_->closing = true;
  }
  if (impl_->reader != nullptr) {
    impl_->reader->set_listener(nullptr);
    impl_->subscriber->delete_datareader(impl_->reader);
    impl_->reader = nullptr;
  }
  impl_->participant->participant->delete_subscriber(impl_->subscriber);
  impl_->subscriber = nullptr;
}

ReaderBase::~ReaderBase() { stop(); }

const std::string& ReaderBase::topic() const { return impl_->topic_name; }
const Qos& ReaderBase::qos() const { return impl_->qos; }
int ReaderBase::matched() const { return impl_->matching.count(); }
bool ReaderBase::wait_for_matched(int count, std::chrono::duration<double> timeout) const {
  return impl_->matching.wait_for(count, timeout);
}

std::uint64_t ReaderBase::received() const {
  std::lock_guard lock(impl_->count_mutex);
  return impl_->count;
}

std::uint64_t ReaderBase::wait_for_sample(std::uint64_t seen, std::chrono::duration<double> timeout) const {
  std::unique_lock lock(impl_->count_mutex);
  impl_->arrived.wait_for(lock, timeout, [&] { return impl_->count > seen; });
  return impl_->count;
}

std::uint64_t ReaderBase::rejected() const {
  std::lock_guard lock(impl_->count_mutex);
  return impl_->refused;
}

std::optional<WriterId> ReaderBase::pinned_writer() const {
  std::lock_guard lock(impl_->pin_mutex);
  return impl_->pinned;
}
std::uint64_t ReaderBase::writer_conflicts() const {
  std::lock_guard lock(impl_->pin_mutex);
  return impl_->conflicts;
}
std::string ReaderBase::writer_conflict() const {
  std::lock_guard lock(impl_->pin_mutex);
  return impl_->conflict_text;
}
void ReaderBase::require_one_writer() const {
  std::lock_guard lock(impl_->pin_mutex);
  if (impl_->conflicts > 0) throw Error(impl_->conflict_text);
}
std::uint64_t ReaderBase::foreign_samples() const {
  std::lock_guard lock(impl_->pin_mutex);
  return impl_->foreign;
}
std::uint64_t ReaderBase::writers_lost() const {
  std::lock_guard lock(impl_->pin_mutex);
  return impl_->losses;
}
std::string ReaderBase::writer_lost() const {
  std::lock_guard lock(impl_->pin_mutex);
  return impl_->lost_text;
}
std::uint64_t ReaderBase::incompatible_writers() const {
  std::lock_guard lock(impl_->pin_mutex);
  return impl_->incompatible;
}
std::string ReaderBase::incompatible_writer() const {
  std::lock_guard lock(impl_->pin_mutex);
  return impl_->incompatible_text;
}
std::string ReaderBase::describe_writer(const WriterId& writer) const { return impl_->describe(writer); }

}  // namespace cgda::dds::detail
