// Map files: a MapSnapshot on disk, so that a later run can load it (a background map for change
// detection). Format "VMAP" version 1, little-endian, documented in docs/map_format.md:
//   header  magic "VNTGMAP\n", version, the MapConfig fields that shape the map (voxel size,
//           truncation, weight cap, integration range, bounds, flags), the initial carve, the
//           integration count and stamp, block count, payload sizes; then a CRC-32 of the header;
//   payload the blocks in ascending (z, y, x) block index order, each its index (3 x int32) and
//           512 voxels (float sdf_m, float weight, uint8 r, g, b, flags), zlib-compressed; then a
//           CRC-32 of the uncompressed payload.
// Loading gives a map bit-identical to the one written: the same blocks, the same voxel bytes.
// Writing is atomic (temp file, then rename).
//
// Errors throw MapFileError with a one-line message that starts with the path: unreadable,
// truncated, not a map file, another version, a checksum mismatch, a bad value in the header, a
// block outside the bounds or given twice, or (check_map_matches) a voxel size or bounds other
// than the run's. Thread safety: reentrant; distinct paths from distinct threads.
#pragma once

#include <filesystem>
#include <stdexcept>

#include "vantage/common/input_error.hpp"
#include "vantage/mapping/map_config.hpp"
#include "vantage/mapping/map_snapshot.hpp"

namespace vantage::mapping {

class MapFileError : public InputError {
 public:
  using InputError::InputError;
};

inline constexpr std::uint32_t kMapFileVersion = 1;
// The file name of a run's map in its results folder.
inline constexpr const char* kMapFileName = "map.vmap";

// Writes the snapshot (its config's `threads` is not stored: it is the reader's business).
void write_map_file(const std::filesystem::path& path, const MapSnapshot& snapshot);

// Reads a map file. The snapshot's config holds the stored fields, with `threads` = 0.
MapSnapshot read_map_file(const std::filesystem::path& path);

// Throws MapFileError "<path>: voxel size 0.05 m does not match the run's map (0.02 m)" (or the
// same for the bounds, to 1e-9 m) when `loaded` cannot stand for a map made with `expected`.
void check_map_matches(const std::filesystem::path& path, const MapSnapshot& loaded,
                       const MapConfig& expected);

}  // namespace vantage::mapping
