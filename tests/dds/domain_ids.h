// Every DDS test case runs on a domain of its own, so that ctest can run
// them in parallel (one ctest entry per test case) without one hearing
// another. tests/dds owns domains 40..49, 50..59 (one writer per stream and
// the robot side that holds), 70..79, 80..89, 100..149 and 170..199 (docs/topics.md).
#pragma once

namespace cgda::dds::test_domain {

inline constexpr int kParticipantLocators = 100;
inline constexpr int kParticipantTwoInstances = 101;
inline constexpr int kParticipantSockets = 102;
inline constexpr int kXmlProfile = 103;
inline constexpr int kReliable = 110;
inline constexpr int kBestEffort = 111;
inline constexpr int kLateJoiner = 112;
inline constexpr int kImage = 113;
inline constexpr int kTypeMismatch = 114;
inline constexpr int kDiscovery = 115;
inline constexpr int kStale = 116;
inline constexpr int kVolatileMissesHistory = 117;
inline constexpr int kTwoProcesses = 120;
inline constexpr int kNamespace = 121;
inline constexpr int kNamespaceEcho = 122;
inline constexpr int kEchoSamples = 130;
inline constexpr int kEchoList = 131;
inline constexpr int kEchoLatched = 132;
inline constexpr int kEchoNobody = 133;
inline constexpr int kEchoNoWriterYet = 134;
inline constexpr int kEchoDomainFlag = 135;
inline constexpr int kEchoDomainEnv = 136;
inline constexpr int kProgress = 140;
inline constexpr int kProgressChecks = 141;
// world_test.cc: cgda-world, cgda-host over DDS, cgda-record.
inline constexpr int kWorldPaint = 170;
inline constexpr int kWorldIntervention = 171;
inline constexpr int kWorldRecord = 172;
inline constexpr int kWorldIron = 173;
// world_test.cc: cgda::dds::WorldServer in the test's own process.
inline constexpr int kWorldServerFollows = 174;
inline constexpr int kWorldServerTicks = 175;
inline constexpr int kWorldServerErrors = 176;
inline constexpr int kWorldServerStall = 179;
// world_test.cc: --domain over CGDA_DOMAIN in cgda-world, cgda-host, cgda-record.
inline constexpr int kDomainEnv = 177;
inline constexpr int kDomainFlag = 178;
// security_test.cc: DDS Security on the robot link.
inline constexpr int kSecurityConfig = 80;
inline constexpr int kSecurityUnauthenticated = 81;
inline constexpr int kSecurityRogue = 82;
inline constexpr int kSecurityTool = 83;
inline constexpr int kSecurityPaint = 84;
inline constexpr int kSecurityOneSidePlainWorld = 86;
inline constexpr int kSecurityOneSideSecuredWorld = 87;
inline constexpr int kSecurityEstop = 85;
// stop_test.cc: cgda-host stopped by a signal, or by a dead world, over DDS.
inline constexpr int kStopSigint = 40;
inline constexpr int kStopDeadWorld = 41;
inline constexpr int kStopReportBeforeMotion = 42;
inline constexpr int kStopWaitingForTheRobot = 43;
// one_writer_test.cc: a reader that takes a stream from one writer.
inline constexpr int kOneWriterReader = 50;
// hold_test.cc: one controller, increasing ids, e-stop, liveliness.
inline constexpr int kWorldOneController = 51;
inline constexpr int kWorldEstop = 52;
inline constexpr int kWorldLivelinessHold = 53;
inline constexpr int kWorldHostKilled = 54;
inline constexpr int kWorldEstopTool = 57;
inline constexpr int kWorldNotObeyed = 104;
// plugins/dds_robot/test/dds_robot_one_writer_test.cc (constants there): 55 (a second
// state writer), 56 (malformed samples), 58 (the target sent again).
// ros2_world_test.cc: cgda-world playing a ROS 2 robot, the ROS 2 tools' view.
inline constexpr int kRos2WorldFollows = 70;
inline constexpr int kRos2WorldRefuses = 71;
inline constexpr int kRos2PaintRun = 72;
inline constexpr int kRos2IronRun = 73;
inline constexpr int kRos2Record = 74;
inline constexpr int kRos2RecordBadInput = 75;
// 70-79 are all taken: the ROS 2 record from the first motion is on 182 (181 is cgda-view's).
inline constexpr int kRos2RecordFromMotion = 182;
inline constexpr int kRos2WorldConfigErrors = 76;
inline constexpr int kRos2WorldOneController = 78;
inline constexpr int kRos2WorldHostKilled = 79;
// progress_publisher_test.cc: progress and summary as std_msgs/String.
inline constexpr int kRos2Progress = 77;
// jog_test.cc: cgda-jog against cgda-world (each in a network namespace too).
inline constexpr int kJogTmux = 183;
inline constexpr int kJogScript = 184;

}  // namespace cgda::dds::test_domain
