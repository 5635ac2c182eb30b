// Cyclone's XCDR1 serializer and reader path for the robot_io message tests and the DDS fuzz
// targets: what a writer puts on the wire and what a reader makes of it.
#pragma once

#include <dds/dds.h>
#include <dds/ddsi/ddsi_cdrstream.h>

#include <cstdint>
#include <vector>

namespace vantage::robot_io {

using Bytes = std::vector<std::uint8_t>;

// The payload (after the 4-byte encapsulation header) as Cyclone writes it in XCDR1.
template <class T>
Bytes serialize(const T& sample, const dds_topic_descriptor_t& desc) {
  dds_ostream_t os;
  dds_ostream_init(&os, 0, 1);  // CDR_ENC_VERSION_1: XCDR1
  dds_stream_write(&os, reinterpret_cast<const char*>(&sample), desc.m_ops);
  Bytes out(os.m_buffer, os.m_buffer + os.m_index);
  dds_ostream_fini(&os);
  return out;
}

// A received sample: the payload is checked by Cyclone's normalizer as a reader's would be,
// then read into memory that Cyclone allocates (freed with the sample).
template <class T>
class Received {
 public:
  Received(Bytes payload, const dds_topic_descriptor_t& desc) : desc_(desc) {
    std::uint32_t offset = 0;
    // An empty payload still comes with a buffer on the wire (Cyclone's arguments are nonnull).
    if (payload.empty()) payload.reserve(1);
    valid_ = dds_stream_normalize_data(reinterpret_cast<char*>(payload.data()), &offset,
                                       static_cast<std::uint32_t>(payload.size()), false, 1,
                                       desc.m_ops) != nullptr;
    if (!valid_) return;
    dds_istream_t is;
    dds_istream_init(&is, static_cast<std::uint32_t>(payload.size()), payload.data(), 1);
    dds_stream_read(&is, reinterpret_cast<char*>(&sample_), desc.m_ops);
    dds_istream_fini(&is);
  }
  ~Received() {
    if (valid_) dds_stream_free_sample(&sample_, desc_.m_ops);
  }
  Received(const Received&) = delete;
  Received& operator=(const Received&) = delete;
  bool valid() const { return valid_; }
  const T& operator*() const { return sample_; }
  const T* operator->() const { return &sample_; }

 private:
  const dds_topic_descriptor_t& desc_;
  T sample_{};
  bool valid_ = false;
};

}  // namespace vantage::robot_io
