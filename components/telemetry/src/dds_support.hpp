// Private DDS plumbing shared by the hub and the subscriber: participant creation with the
// one-line error, topics, QoS, and conversion between the plain samples and the idlc types.
// Thread safety: the functions are reentrant; DDS entities may be used from any thread.
#pragma once

#include <dds/dds.h>

#include <array>
#include <string>

#include "vantage.h"
#include "vantage/telemetry/dds_participant.hpp"
#include "vantage/telemetry/samples.hpp"
#include "vantage/telemetry/telemetry_subscriber.hpp"

namespace vantage::telemetry::detail {

using telemetry::DdsEntity;

// Telemetry's start errors ("telemetry: cannot start DDS ...").
[[noreturn]] inline void throw_start_error(int domain_id, const std::string& what,
                                           dds_return_t rc) {
  telemetry::throw_start_error("telemetry", domain_id, what, rc);
}
// Creates a participant on `domain_id`, counted (TelemetryHub::participants_created()).
DdsEntity create_participant(int domain_id);

// The idlc descriptor of a topic.
const dds_topic_descriptor_t* descriptor(Topic topic);

// Writer and reader QoS of a topic (see docs/telemetry.md). Caller owns the result
// (dds_delete_qos). reader_depth: keep-last depth of readers of best-effort topics.
dds_qos_t* writer_qos(Topic topic);
dds_qos_t* reader_qos(Topic topic, int reader_depth);

// Sample <-> idlc type. to_dds for RunSummary points into `summary`'s strings (no copy): keep
// `summary` alive until the write returns.
void to_dds(const CameraPoseSample& s, vantage_CameraPose& d);
void to_dds(const MapStatsSample& s, vantage_MapStats& d);
void to_dds(const ViewSelectionStatsSample& s, vantage_ViewSelectionStats& d);
void to_dds(const ComponentTimingSample& s, vantage_ComponentTiming& d);
void to_dds(const ObjectStatsSample& s, vantage_ObjectStats& d);
void to_dds(const RunSummarySample& s, vantage_RunSummary& d);

CameraPoseSample from_dds(const vantage_CameraPose& d);
MapStatsSample from_dds(const vantage_MapStats& d);
ViewSelectionStatsSample from_dds(const vantage_ViewSelectionStats& d);
ComponentTimingSample from_dds(const vantage_ComponentTiming& d);
ObjectStatsSample from_dds(const vantage_ObjectStats& d);
RunSummarySample from_dds(const vantage_RunSummary& d);

// Counts participants created (TelemetryHub::participants_created()).
void count_participant();
std::uint64_t participants_created_count();

}  // namespace vantage::telemetry::detail
