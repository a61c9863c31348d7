// A reader that takes its stream from one writer (Qos::one_writer): it pins
// the first writer, drops and counts a second writer's samples and words the
// conflict with the topic and both writers (GUIDs and participant names);
// a malformed sample (the typed reader's check) is dropped and counted,
// never the latest; the pin is released when its writer goes away.
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cgda/dds/participant.h"
#include "cgda/dds/publisher.h"
#include "cgda/dds/stamp.h"
#include "cgda/dds/subscriber.h"
#include "cgda/error.h"
#include "domain_ids.h"

namespace cgda::dds {
namespace {

using testing::AllOf;
using testing::HasSubstr;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

Participant participant(const std::string& name) {
  ParticipantOptions o;
  o.domain_id = test_domain::kOneWriterReader;
  o.name = name;
  return Participant(o);
}

msg::JointState state(double position) {
  msg::JointState s;
  s.stamp(now_stamp());
  s.part("rightArm");
  s.names({"r_elbow_pitch"});
  s.positions({position});
  return s;
}

template <class Pred>
bool eventually(Pred pred, std::chrono::duration<double> timeout = 10s) {
  for (auto deadline = Clock::now() + timeout; Clock::now() < deadline; std::this_thread::sleep_for(5ms))
    if (pred()) return true;
  return pred();
}

TEST(OneWriter, PinsTheFirstWriterNamesASecondAndDropsMalformedSamples) {
  const Participant host = participant("reader_host");
  const Participant a = participant("writer_a"), b = participant("writer_b");
  Subscriber<msg::JointState> reader(host, "teo/rightArm/state", Qos::sensor().from_one_writer(), {},
                                     [](const msg::JointState& s) {
                                       return s.positions().size() == 1 && std::isfinite(s.positions()[0])
                                                  ? std::string()
                                                  : std::string("not one finite position");
                                     });
  auto first = std::make_unique<Publisher<msg::JointState>>(a, "teo/rightArm/state", Qos::sensor());
  ASSERT_TRUE(reader.wait_for_matched(1, 10s));
  ASSERT_TRUE(eventually([&] {
    first->write(state(0.1));
    return reader.received() > 0;
  }));
  const auto pinned = reader.pinned_writer();
  ASSERT_TRUE(pinned.has_value());
  EXPECT_EQ(reader.latest()->writer, *pinned);
  EXPECT_NO_THROW(reader.require_one_writer());

  // A second writer: a conflict as soon as it matches, its samples dropped.
  Publisher<msg::JointState> second(b, "teo/rightArm/state", Qos::sensor());
  ASSERT_TRUE(eventually([&] { return reader.writer_conflicts() > 0; }));
  ASSERT_TRUE(eventually([&] {
    second.write(state(9.0));
    return reader.foreign_samples() > 0;
  }));
  EXPECT_EQ(reader.writer_conflicts(), 1u);  // one per writer, not one per sample
  const std::string conflict = reader.writer_conflict();
  EXPECT_THAT(conflict, AllOf(HasSubstr("DDS topic 'teo/rightArm/state': a second writer"),
                              HasSubstr("(participant 'writer_b')"), HasSubstr("(participant 'writer_a')")))
      << conflict;
  EXPECT_THROW(reader.require_one_writer(), Error);
  EXPECT_EQ(reader.latest()->data.positions()[0], 0.1);

  // A malformed sample of the pinned writer: dropped, counted, not the latest.
  const auto before = reader.received();
  first->write(state(std::nan("")));
  ASSERT_TRUE(eventually([&] { return reader.rejected() == 1; }));
  EXPECT_EQ(reader.last_rejection(), "not one finite position");
  EXPECT_EQ(reader.received(), before);
  EXPECT_EQ(reader.latest()->data.positions()[0], 0.1);

  // The pinned writer goes away: the pin is released, the next writer to send is taken.
  first.reset();
  ASSERT_TRUE(eventually([&] { return reader.writers_lost() == 1; }));
  EXPECT_THAT(reader.writer_lost(), AllOf(HasSubstr("(participant 'writer_a')"), HasSubstr("went away")));
  ASSERT_TRUE(eventually([&] {
    second.write(state(0.2));
    return reader.latest() && reader.latest()->data.positions()[0] == 0.2;
  }));
  EXPECT_NE(reader.pinned_writer(), pinned);
}

}  // namespace
}  // namespace cgda::dds
