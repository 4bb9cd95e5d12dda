// SPDX-License-Identifier: Apache-2.0
// Round trips on loopback through the RAII wrapper: every topic, QoS behaviour (transient-local
// late joiners, keep-last depth), partition isolation.
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "daemon/dds/entity.hpp"
#include "daemon/dds/json_codec.hpp"
#include "dds_test_util.hpp"

namespace {

namespace dds = torsion::daemon::dds;
using dds::test::eventually;
using dds::test::fill_indicators;
using std::chrono::milliseconds;
using std::chrono::seconds;

// One participant with a writer or reader for T: the pieces a test needs, in order.
template <class T>
struct Side {
  Side(const dds::Domain& domain, const dds::DdsConfig& config, bool writer_side)
      : participant(domain),
        topic(dds::make_topic<T>(participant, config)),
        group(writer_side ? dds::make_publisher(participant, config.partition)
                          : dds::make_subscriber(participant, config.partition)) {
    const dds::Qos qos = dds::topic_qos(dds::TopicTraits<T>::kKind, config);
    if (writer_side) writer.emplace(group.handle(), topic, qos);
    else reader.emplace(group.handle(), topic, qos);
  }
  // Takes everything available as JSON.
  std::vector<nlohmann::json> take() {
    std::vector<nlohmann::json> out;
    (void)reader->take_each<T>([&](const T& s, const dds_sample_info_t&) { out.push_back(dds::to_json(s)); });
    return out;
  }
  // Collects samples until `n` arrived or the timeout.
  std::vector<nlohmann::json> collect(std::size_t n, milliseconds timeout = milliseconds(5000)) {
    std::vector<nlohmann::json> all;
    eventually([&] {
      for (auto& j : take()) all.push_back(std::move(j));
      return all.size() >= n;
    }, timeout);
    return all;
  }
  dds::Participant participant;
  dds::Topic topic;
  dds::Entity group;
  std::optional<dds::Writer> writer;
  std::optional<dds::Reader> reader;
};

TEST(DdsRoundTrip, IndicatorsArriveIntact) {
  const auto config = dds::test::unique_config();
  dds::Domain domain(config);
  Side<dds::FaultIndicators> pub(domain, config, true);
  Side<dds::FaultIndicators> sub(domain, config, false);
  ASSERT_TRUE(pub.writer->wait_for_readers(1, seconds(5)));
  dds::FaultIndicators s;
  torsion_topics_FamilyIndicator families[2];
  fill_indicators(s, "carrier", 42, families);
  ASSERT_TRUE(pub.writer->write(&s));
  const auto got = sub.collect(1);
  ASSERT_EQ(got.size(), 1U);
  const auto& j = got[0];
  EXPECT_EQ(j["channel"], "carrier");
  EXPECT_EQ(j["window_index"], 42);
  EXPECT_EQ(j["window_start_ns"], s.window_start_ns);
  EXPECT_DOUBLE_EQ(j["carrier_speed_hz"].get<double>(), s.carrier_speed_hz);
  EXPECT_DOUBLE_EQ(j["kurtosis"]["med"].get<double>(), 12.5);
  EXPECT_EQ(j["diagnosis"]["state"], "inner_race");
  EXPECT_DOUBLE_EQ(j["diagnosis"]["confidence"].get<double>(), 0.875);
  EXPECT_EQ(j["health"], "healthy");
  ASSERT_EQ(j["families"].size(), 2U);
  EXPECT_EQ(j["families"][0]["family"], "inner_race");
  EXPECT_EQ(j["families"][0]["harmonics_found"], 4);
  EXPECT_DOUBLE_EQ(j["families"][1]["expected_hz"].get<double>(), 27.0);
  EXPECT_EQ(j["quality"]["flags"], nlohmann::json({"gap", "window_gap"}));
  EXPECT_EQ(j["quality"]["gap_samples"], 12);
  EXPECT_DOUBLE_EQ(j["band"]["low_hz"].get<double>(), 1200.0);
  EXPECT_DOUBLE_EQ(j["band"]["spectral_kurtosis"].get<double>(), 7.5);
}

TEST(DdsRoundTrip, SpectrumMagnitudesArriveIntact) {
  const auto config = dds::test::unique_config();
  dds::Domain domain(config);
  Side<dds::OrderSpectrum> pub(domain, config, true);
  Side<dds::OrderSpectrum> sub(domain, config, false);
  ASSERT_TRUE(pub.writer->wait_for_readers(1, seconds(5)));
  std::vector<float> magnitudes(4096);
  for (std::size_t i = 0; i < magnitudes.size(); ++i) magnitudes[i] = 0.001F * static_cast<float>(i % 97);
  dds::OrderSpectrum s{};
  dds::set_string(s.channel, "carrier");
  s.kind = torsion_topics_SPECTRUM_ENVELOPE;
  s.window_index = 3;
  s.order_resolution = 0.125;
  s.magnitudes._buffer = magnitudes.data();
  s.magnitudes._length = static_cast<std::uint32_t>(magnitudes.size());
  s.magnitudes._maximum = s.magnitudes._length;
  s.magnitudes._release = false;
  // Best-effort: repeat until one arrives (loopback rarely loses any).
  std::vector<nlohmann::json> got;
  ASSERT_TRUE(eventually([&] {
    (void)pub.writer->write(&s);
    got = sub.take();
    return !got.empty();
  }));
  const auto& j = got.back();
  EXPECT_EQ(j["kind"], "envelope");
  EXPECT_DOUBLE_EQ(j["order_resolution"].get<double>(), 0.125);
  ASSERT_EQ(j["magnitudes"].size(), magnitudes.size());
  for (std::size_t i = 0; i < magnitudes.size(); ++i) {
    ASSERT_FLOAT_EQ(j["magnitudes"][i].get<float>(), magnitudes[i]) << i;
  }
}

TEST(DdsRoundTrip, StatusAndAlarmArriveIntact) {
  const auto config = dds::test::unique_config();
  dds::Domain domain(config);
  Side<dds::Status> status_pub(domain, config, true);
  Side<dds::Alarm> alarm_pub(domain, config, true);
  Side<dds::Status> status_sub(domain, config, false);
  Side<dds::Alarm> alarm_sub(domain, config, false);

  torsion_topics_ChannelStatus channels[1]{};
  dds::set_string(channels[0].name, "carrier");
  channels[0].diagnosis = torsion_topics_DIAGNOSIS_OUTER_RACE;
  channels[0].ring_fill = 0.5;
  torsion_topics_DropCount drops[1]{};
  dds::set_string(drops[0].reason, "ring_overrun");
  drops[0].count = 77;
  channels[0].drops = {1, 1, drops, false};
  dds::Status st{};
  dds::set_string(st.node, "node-a");
  st.uptime_s = 12.5;
  st.channels = {1, 1, channels, false};
  ASSERT_TRUE(status_pub.writer->write(&st));

  dds::Alarm al{};
  dds::set_string(al.channel, "carrier");
  al.previous = torsion_topics_DIAGNOSIS_HEALTHY;
  al.state = torsion_topics_DIAGNOSIS_OUTER_RACE;
  al.severity = torsion_topics_SEVERITY_ALARM;
  al.windows_confirming = 3;
  dds::set_string(al.message, "outer race fault confirmed");
  ASSERT_TRUE(alarm_pub.writer->write(&al));

  const auto s = status_sub.collect(1);
  ASSERT_EQ(s.size(), 1U);
  EXPECT_EQ(s[0]["node"], "node-a");
  EXPECT_DOUBLE_EQ(s[0]["uptime_s"].get<double>(), 12.5);
  ASSERT_EQ(s[0]["channels"].size(), 1U);
  EXPECT_EQ(s[0]["channels"][0]["diagnosis"], "outer_race");
  EXPECT_EQ(s[0]["channels"][0]["drops"]["ring_overrun"], 77);
  const auto a = alarm_sub.collect(1);
  ASSERT_EQ(a.size(), 1U);
  EXPECT_EQ(a[0]["severity"], "alarm");
  EXPECT_EQ(a[0]["previous"], "healthy");
  EXPECT_EQ(a[0]["state"], "outer_race");
  EXPECT_EQ(a[0]["message"], "outer race fault confirmed");
}

TEST(DdsRoundTrip, LateJoinerReceivesTheLastIndicatorsPerChannel) {
  auto config = dds::test::unique_config();
  config.indicator_depth = 2;
  dds::Domain domain(config);
  Side<dds::FaultIndicators> pub(domain, config, true);
  torsion_topics_FamilyIndicator families[2];
  for (std::uint64_t w = 1; w <= 5; ++w) {
    for (const char* channel : {"a", "b"}) {
      dds::FaultIndicators s;
      fill_indicators(s, channel, w, families);
      ASSERT_TRUE(pub.writer->write(&s));
    }
  }
  // Joins after everything was written: transient-local replays the last 2 per channel.
  Side<dds::FaultIndicators> late(domain, config, false);
  const auto got = late.collect(4);
  ASSERT_EQ(got.size(), 4U);
  std::map<std::string, std::vector<int>> windows;
  for (const auto& j : got) windows[j["channel"]].push_back(j["window_index"]);
  EXPECT_EQ(windows["a"], (std::vector<int>{4, 5}));
  EXPECT_EQ(windows["b"], (std::vector<int>{4, 5}));
  // Nothing more arrives.
  std::this_thread::sleep_for(milliseconds(200));
  EXPECT_TRUE(late.take().empty());
}

TEST(DdsRoundTrip, LateJoinerInAnotherProcessParticipantGetsLastStatus) {
  const auto config = dds::test::unique_config();
  dds::Domain domain(config);
  Side<dds::Status> pub(domain, config, true);
  for (int i = 1; i <= 3; ++i) {
    dds::Status st{};
    dds::set_string(st.node, "n");
    st.uptime_s = i;
    ASSERT_TRUE(pub.writer->write(&st));
  }
  Side<dds::Status> late(domain, config, false);
  const auto got = late.collect(1);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_DOUBLE_EQ(got[0]["uptime_s"].get<double>(), 3.0);
}

TEST(DdsRoundTrip, OtherPartitionSeesNothing) {
  const auto config = dds::test::unique_config();
  auto other = config;
  other.partition += "-other";
  dds::Domain domain(config);
  Side<dds::FaultIndicators> pub(domain, config, true);
  Side<dds::FaultIndicators> sub(domain, other, false);
  Side<dds::FaultIndicators> same(domain, config, false);
  ASSERT_TRUE(pub.writer->wait_for_readers(1, seconds(5)));
  std::this_thread::sleep_for(milliseconds(200));  // give the other partition a chance to match
  EXPECT_EQ(pub.writer->matched(), 1U);
  torsion_topics_FamilyIndicator families[2];
  dds::FaultIndicators s;
  fill_indicators(s, "c", 1, families);
  ASSERT_TRUE(pub.writer->write(&s));
  EXPECT_EQ(same.collect(1).size(), 1U);
  EXPECT_TRUE(sub.take().empty());
}

TEST(DdsRoundTrip, WaitSetWakesOnDataAndOnTrigger) {
  const auto config = dds::test::unique_config();
  dds::Domain domain(config);
  Side<dds::Alarm> pub(domain, config, true);
  Side<dds::Alarm> sub(domain, config, false);
  dds::WaitSet ws(sub.participant);
  ws.attach_data(*sub.reader);
  EXPECT_EQ(ws.wait(milliseconds(50)), 0);  // nothing yet: times out
  ws.trigger();
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_GE(ws.wait(seconds(5)), 1);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, seconds(1));
  dds::Alarm al{};
  dds::set_string(al.channel, "x");
  ASSERT_TRUE(pub.writer->wait_for_readers(1, seconds(5)));
  ASSERT_TRUE(pub.writer->write(&al));
  EXPECT_GE(ws.wait(seconds(5)), 1);
  EXPECT_EQ(sub.take().size(), 1U);
}

TEST(DdsRoundTrip, SecondDomainWithSameIdIsRefusedWithContext) {
  const auto config = dds::test::unique_config();
  dds::Domain domain(config);
  try {
    dds::Domain again(config);
    FAIL() << "expected DdsError";
  } catch (const dds::DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("already exists"), std::string::npos) << e.what();
  }
}

TEST(DdsRoundTrip, ShippedLoopbackProfileFileWorks) {
  auto config = dds::test::unique_config();
  config.network = std::string(TORSION_SOURCE_DIR) + "/configs/dds/loopback.xml";
  dds::Domain domain(config);
  Side<dds::Alarm> pub(domain, config, true);
  Side<dds::Alarm> sub(domain, config, false);
  dds::Alarm al{};
  dds::set_string(al.channel, "x");
  ASSERT_TRUE(pub.writer->write(&al));
  EXPECT_EQ(sub.collect(1).size(), 1U);
}

TEST(DdsRoundTrip, BadProfileIsRefused) {
  auto config = dds::test::unique_config();
  EXPECT_THROW(dds::Domain(config.domain_id, "<CycloneDDS><Domain><NoSuchElement/></Domain></CycloneDDS>"),
               dds::DdsError);
}

}  // namespace
