// DDS entities shared by Vantage's DDS users (telemetry, robot I/O): an owning handle and the
// participant whose failure to start is one line naming the domain and CYCLONEDDS_URI.
// Thread safety: the functions are reentrant; DDS entities may be used from any thread.
#pragma once

#include <dds/dds.h>

#include <string>
#include <string_view>

namespace vantage::telemetry {

// Owns one DDS entity; dds_delete on destruction (which deletes its children too).
class DdsEntity {
 public:
  DdsEntity() = default;
  explicit DdsEntity(dds_entity_t e) : e_(e) {}
  DdsEntity(DdsEntity&& o) noexcept : e_(o.e_) { o.e_ = 0; }
  DdsEntity& operator=(DdsEntity&& o) noexcept;
  DdsEntity(const DdsEntity&) = delete;
  DdsEntity& operator=(const DdsEntity&) = delete;
  ~DdsEntity() { reset(); }
  void reset() noexcept;
  dds_entity_t get() const { return e_; }

 private:
  dds_entity_t e_ = 0;
};

// Throws std::runtime_error "<who>: cannot start DDS (domain N): <what> failed: <reason>
// (CYCLONEDDS_URI=...)" for a failed DDS call `what` with return code `rc`.
[[noreturn]] void throw_start_error(std::string_view who, int domain_id, const std::string& what,
                                    dds_return_t rc);

// A participant on `domain_id` (configured by CYCLONEDDS_URI); throws as throw_start_error.
DdsEntity create_participant(int domain_id, std::string_view who = "telemetry");

}  // namespace vantage::telemetry
