#include "vantage/telemetry/telemetry_subscriber.hpp"

#include <stdexcept>
#include <string>

#include "dds_support.hpp"

namespace vantage::telemetry {

namespace {
constexpr int kReaderDepth = 64;  // keep-last depth of best-effort readers, per instance
constexpr std::size_t kTakeBatch = 32;

template <class DdsType>
void take_all(dds_entity_t reader, std::vector<AnySample>& out, std::size_t& appended) {
  void* samples[kTakeBatch];
  dds_sample_info_t infos[kTakeBatch];
  while (true) {
    samples[0] = nullptr;  // loan
    const dds_return_t n = dds_take(reader, samples, infos, kTakeBatch, kTakeBatch);
    if (n <= 0) return;
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      out.emplace_back(detail::from_dds(*static_cast<const DdsType*>(samples[i])));
      ++appended;
    }
    dds_return_loan(reader, samples, n);
    if (static_cast<std::size_t>(n) < kTakeBatch) return;
  }
}
}  // namespace

std::vector<Topic> all_topics() {
  return {Topic::kCameraPose,      Topic::kMapStats,    Topic::kViewSelectionStats,
          Topic::kComponentTiming, Topic::kObjectStats, Topic::kRunSummary};
}

const char* topic_name(Topic topic) {
  switch (topic) {
    case Topic::kCameraPose:
      return kCameraPoseTopic;
    case Topic::kMapStats:
      return kMapStatsTopic;
    case Topic::kViewSelectionStats:
      return kViewSelectionStatsTopic;
    case Topic::kComponentTiming:
      return kComponentTimingTopic;
    case Topic::kObjectStats:
      return kObjectStatsTopic;
    case Topic::kRunSummary:
      return kRunSummaryTopic;
  }
  return "?";
}

std::optional<Topic> parse_topic(std::string_view name) {
  constexpr std::string_view prefix = "vantage/";
  for (Topic t : all_topics()) {
    const std::string_view full = topic_name(t);
    if (name == full || name == full.substr(prefix.size())) return t;
  }
  return std::nullopt;
}

struct TelemetrySubscriber::Dds {
  detail::DdsEntity participant;
  dds_entity_t waitset = 0;
  dds_entity_t readers[kTopicCount] = {};
};

TelemetrySubscriber::TelemetrySubscriber(int domain_id, std::vector<Topic> topics) {
  if (topics.empty()) throw std::invalid_argument("telemetry: no topic to subscribe to");
  auto dds = std::make_unique<Dds>();
  dds->participant = detail::create_participant(domain_id);
  const dds_entity_t participant = dds->participant.get();
  dds->waitset = dds_create_waitset(participant);
  if (dds->waitset < 0) detail::throw_start_error(domain_id, "dds_create_waitset", dds->waitset);
  for (Topic topic : topics) {
    const int index = static_cast<int>(topic);
    if (dds->readers[index] > 0) continue;  // listed twice
    const dds_entity_t t = dds_create_topic(participant, detail::descriptor(topic),
                                            topic_name(topic), nullptr, nullptr);
    if (t < 0) {
      detail::throw_start_error(domain_id, std::string("dds_create_topic ") + topic_name(topic), t);
    }
    dds_qos_t* qos = detail::reader_qos(topic, kReaderDepth);
    const dds_entity_t r = dds_create_reader(participant, t, qos, nullptr);
    dds_delete_qos(qos);
    if (r < 0) {
      detail::throw_start_error(domain_id, std::string("dds_create_reader ") + topic_name(topic),
                                r);
    }
    const dds_entity_t condition = dds_create_readcondition(r, DDS_ANY_STATE);
    if (condition < 0) {
      detail::throw_start_error(domain_id, "dds_create_readcondition", condition);
    }
    const dds_return_t rc = dds_waitset_attach(dds->waitset, condition, index);
    if (rc < 0) detail::throw_start_error(domain_id, "dds_waitset_attach", rc);
    dds->readers[index] = r;
  }
  dds_ = std::move(dds);
}

TelemetrySubscriber::~TelemetrySubscriber() = default;

std::size_t TelemetrySubscriber::wait(std::vector<AnySample>& out, double timeout_s) {
  const dds_duration_t timeout = timeout_s > 0.0 ? static_cast<dds_duration_t>(timeout_s * 1e9) : 0;
  dds_attach_t triggered[kTopicCount];
  const dds_return_t n = dds_waitset_wait(dds_->waitset, triggered, kTopicCount, timeout);
  if (n <= 0) return 0;
  std::size_t appended = 0;
  for (std::size_t i = 0; i < kTopicCount; ++i) {
    const dds_entity_t r = dds_->readers[i];
    if (r <= 0) continue;
    switch (static_cast<Topic>(i)) {
      case Topic::kCameraPose:
        take_all<vantage_CameraPose>(r, out, appended);
        break;
      case Topic::kMapStats:
        take_all<vantage_MapStats>(r, out, appended);
        break;
      case Topic::kViewSelectionStats:
        take_all<vantage_ViewSelectionStats>(r, out, appended);
        break;
      case Topic::kComponentTiming:
        take_all<vantage_ComponentTiming>(r, out, appended);
        break;
      case Topic::kObjectStats:
        take_all<vantage_ObjectStats>(r, out, appended);
        break;
      case Topic::kRunSummary:
        take_all<vantage_RunSummary>(r, out, appended);
        break;
    }
  }
  return appended;
}

std::size_t TelemetrySubscriber::matched_writers(Topic topic) const {
  const dds_entity_t r = dds_->readers[static_cast<int>(topic)];
  if (r <= 0) return 0;
  dds_subscription_matched_status_t status{};
  if (dds_get_subscription_matched_status(r, &status) < 0) return 0;
  return status.current_count;
}

}  // namespace vantage::telemetry
