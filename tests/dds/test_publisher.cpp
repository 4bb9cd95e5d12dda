// SPDX-License-Identifier: Apache-2.0
// dds::Publisher over a stand-in ResultSource: every record becomes indicators, spectra and (when
// present) an alarm; Status every period; stop() drains what is left.
#include <deque>
#include <mutex>

#include <gtest/gtest.h>

#include "daemon/dds/json_codec.hpp"
#include "daemon/dds/publisher.hpp"
#include "dds_test_util.hpp"
#include "record_fixture.hpp"

namespace {

namespace dds = torsion::daemon::dds;
namespace diag = torsion::diag;
namespace pipeline = torsion::daemon::pipeline;
using dds::test::eventually;
using std::chrono::milliseconds;
using std::chrono::seconds;

class FakeSource final : public dds::ResultSource {
 public:
  void push(std::unique_ptr<pipeline::AnalysisRecord> r) {
    std::lock_guard lock(mutex_);
    records_.push_back(std::move(r));
  }
  bool pop(pipeline::AnalysisRecord& out) noexcept override {
    std::lock_guard lock(mutex_);
    if (records_.empty()) return false;
    out = *records_.front();
    records_.pop_front();
    return true;
  }
  pipeline::StatusSnapshot status() const override {
    ++status_calls;
    pipeline::StatusSnapshot s;
    s.uptime_s = static_cast<double>(status_calls.load());
    pipeline::ChannelStatus c;
    c.name = "carrier";
    c.drops.push_back({"ring_overrun_oldest", 5});
    s.channels.push_back(c);
    if (throw_in_status) throw std::runtime_error("status failed");
    return s;
  }
  mutable std::atomic<int> status_calls{0};
  std::atomic<bool> throw_in_status{false};

 private:
  std::mutex mutex_;
  std::deque<std::unique_ptr<pipeline::AnalysisRecord>> records_;
};

template <class T>
struct Sub {
  Sub(const dds::Domain& domain, const dds::DdsConfig& config)
      : participant(domain),
        topic(dds::make_topic<T>(participant, config)),
        subscriber(dds::make_subscriber(participant, config.partition)),
        reader(subscriber.handle(), topic, dds::topic_qos(dds::TopicTraits<T>::kKind, config)) {}
  void poll() {
    (void)reader.template take_each<T>([&](const T& s, const dds_sample_info_t&) { got.push_back(dds::to_json(s)); });
  }
  bool wait_for(std::size_t n, milliseconds timeout = milliseconds(5000)) {
    return eventually([&] { poll(); return got.size() >= n; }, timeout);
  }
  dds::Participant participant;
  dds::Topic topic;
  dds::Entity subscriber;
  dds::Reader reader;
  std::vector<nlohmann::json> got;
};

TEST(DdsPublisher, PublishesEveryTopicForEachRecord) {
  auto config = dds::test::unique_config();
  config.node = "test-node";
  FakeSource source;
  dds::Publisher publisher(config, milliseconds(50));
  Sub<dds::FaultIndicators> indicators(publisher.domain(), config);
  Sub<dds::OrderSpectrum> spectra(publisher.domain(), config);
  Sub<dds::Alarm> alarms(publisher.domain(), config);
  Sub<dds::Status> status(publisher.domain(), config);
  publisher.start(source);
  ASSERT_TRUE(eventually([&] { return publisher.indicator_subscribers() == 1; }));
  for (std::uint64_t w = 1; w <= 3; ++w) {
    auto r = dds::test::make_record("carrier", w);
    if (w == 2) r->alarm = {true, diag::DiagnosisState::healthy, diag::DiagnosisState::inner_race, 0.9, 3, 1};
    source.push(std::move(r));
  }
  ASSERT_TRUE(indicators.wait_for(3));
  ASSERT_TRUE(alarms.wait_for(1));
  ASSERT_TRUE(status.wait_for(2));  // every 50 ms
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(indicators.got[i]["channel"], "carrier");
    EXPECT_EQ(indicators.got[i]["window_index"], i + 1);
    EXPECT_EQ(indicators.got[i]["diagnosis"]["state"], "inner_race");
  }
  EXPECT_EQ(alarms.got[0]["state"], "inner_race");
  EXPECT_EQ(alarms.got[0]["window_index"], 2);
  EXPECT_EQ(status.got.back()["node"], "test-node");
  EXPECT_EQ(status.got.back()["channels"][0]["drops"]["ring_overrun_oldest"], 5);
  // Spectra are best-effort keep-last 1: at least the newest of each kind arrives.
  ASSERT_TRUE(eventually([&] {
    spectra.poll();
    bool raw = false, env = false;
    for (const auto& j : spectra.got) {
      raw |= j["kind"] == "raw_ias" && j["window_index"] == 3;
      env |= j["kind"] == "envelope" && j["window_index"] == 3;
    }
    return raw && env;
  }));
  publisher.stop();
  // 3 indicators + 6 spectra + 1 alarm + the status samples.
  EXPECT_GE(publisher.published(), 10U + 2U);
  EXPECT_EQ(publisher.errors(), 0U);
}

TEST(DdsPublisher, StopDrainsTheSourceAndLateJoinersGetTheLastIndicators) {
  auto config = dds::test::unique_config();
  config.publish_spectra = false;
  config.indicator_depth = 4;
  FakeSource source;
  dds::Publisher publisher(config, seconds(10));
  for (std::uint64_t w = 1; w <= 6; ++w) source.push(dds::test::make_record("carrier", w));
  publisher.start(source);
  publisher.stop();  // drains all six even if the thread had not run yet
  EXPECT_FALSE(source.pop(*dds::test::make_record("x", 0)));
  // 6 indicators + the final Status (+ the first period's, if the thread ran before stop()).
  EXPECT_GE(publisher.published(), 7U);
  EXPECT_LE(publisher.published(), 8U);
  Sub<dds::FaultIndicators> late(publisher.domain(), config);
  ASSERT_TRUE(late.wait_for(4));
  std::this_thread::sleep_for(milliseconds(100));
  late.poll();
  ASSERT_EQ(late.got.size(), 4U);  // keep-last 4
  EXPECT_EQ(late.got.front()["window_index"], 3);
  EXPECT_EQ(late.got.back()["window_index"], 6);
  Sub<dds::Status> late_status(publisher.domain(), config);
  ASSERT_TRUE(late_status.wait_for(1));
  // Counted before the final Status itself was written.
  EXPECT_EQ(late_status.got.back()["published"], publisher.published() - 1);
}

TEST(DdsPublisher, StatusFailureIsCountedNotFatal) {
  auto config = dds::test::unique_config();
  FakeSource source;
  source.throw_in_status = true;
  dds::Publisher publisher(config, milliseconds(10));
  publisher.start(source);
  ASSERT_TRUE(eventually([&] { return publisher.errors() >= 2; }));
  source.throw_in_status = false;
  source.push(dds::test::make_record("c", 1));
  ASSERT_TRUE(eventually([&] { return publisher.published() >= 3; }));  // indicators + 2 spectra
  publisher.stop();
  publisher.stop();  // idempotent
}

TEST(DdsPublisher, RefusesBadArguments) {
  auto config = dds::test::unique_config();
  EXPECT_THROW(dds::Publisher(config, milliseconds(0)), std::invalid_argument);
  FakeSource source;
  dds::Publisher publisher(config, seconds(1));
  publisher.start(source);
  EXPECT_THROW(publisher.start(source), std::logic_error);
}

TEST(DdsPublisher, BadNetworkProfileThrowsWithContext) {
  auto config = dds::test::unique_config();
  config.network = "/no/such/profile.xml";
  try {
    dds::Publisher publisher(config);
    FAIL() << "expected an exception";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("/no/such/profile.xml"), std::string::npos) << e.what();
  }
}

}  // namespace
