#include "vantage/mapping/map_file.hpp"

#include <zlib.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "vantage/common/file_io.hpp"

namespace vantage::mapping {

namespace {

static_assert(std::endian::native == std::endian::little, "map files are written as-is");

constexpr char kMagic[8] = {'V', 'N', 'T', 'G', 'M', 'A', 'P', '\n'};
constexpr std::uint32_t kFlagIntegrateColor = 1;
constexpr std::uint32_t kFlagUnmeasuredSurfacesAreFrontier = 2;
constexpr std::size_t kVoxelBytes = 12;
constexpr std::size_t kBlockRecordBytes = 12 + kBlockVoxels * kVoxelBytes;
// A header holds at most this many carve shapes (a sanity limit against corrupt counts).
constexpr std::uint32_t kMaxCarveShapes = 1u << 16;

std::uint32_t crc32_of(const char* data, std::size_t size) {
  uLong crc = crc32(0L, Z_NULL, 0);
  // zlib's length is a uInt: feed large buffers in pieces.
  while (size > 0) {
    const std::size_t n = std::min<std::size_t>(size, 1u << 30);
    crc = crc32(crc, reinterpret_cast<const Bytef*>(data), static_cast<uInt>(n));
    data += n;
    size -= n;
  }
  return static_cast<std::uint32_t>(crc);
}

template <class T>
void put(std::string& out, T value) {
  const char* bytes = reinterpret_cast<const char*>(&value);
  out.append(bytes, sizeof value);
}
void put_vec3(std::string& out, const Vec3& v) {
  for (int i = 0; i < 3; ++i) put(out, v[i]);
}

// Bounds-checked little-endian reads from a byte buffer; running past the end throws naming
// what was being read.
class Reader {
 public:
  Reader(const std::filesystem::path& path, const std::string& bytes, std::size_t end)
      : path_(path), bytes_(bytes), end_(end) {}
  template <class T>
  T get(const char* what) {
    if (end_ - pos_ < sizeof(T)) fail(std::string("truncated: the file ends in the ") + what);
    T value;
    std::memcpy(&value, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return value;
  }
  Vec3 get_vec3(const char* what) {
    Vec3 v;
    for (int i = 0; i < 3; ++i) v[i] = get<double>(what);
    return v;
  }
  std::size_t pos() const { return pos_; }
  [[noreturn]] void fail(const std::string& what) const {
    throw MapFileError(path_.string() + ": " + what);
  }

 private:
  const std::filesystem::path& path_;
  const std::string& bytes_;
  std::size_t end_;
  std::size_t pos_ = 0;
};

std::string format_vec3(const Vec3& v) {
  std::ostringstream os;
  os << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return os.str();
}

}  // namespace

void write_map_file(const std::filesystem::path& path, const MapSnapshot& snapshot) {
  const MapConfig& c = snapshot.config();
  const FreeRegion& carve = snapshot.initial_carve();

  // Blocks in ascending (z, y, x) order: the file does not depend on the hash table's history.
  std::vector<const TsdfBlock*> blocks;
  blocks.reserve(snapshot.block_count());
  snapshot.layer().for_each([&](const TsdfLayer::Entry& e) { blocks.push_back(e.block.get()); });
  std::sort(blocks.begin(), blocks.end(), [](const TsdfBlock* a, const TsdfBlock* b) {
    return std::tie(a->index.z, a->index.y, a->index.x) <
           std::tie(b->index.z, b->index.y, b->index.x);
  });

  // Compressed record by record: an apartment's map at 2 cm is ~0.4 GB raw, and a copy of it in
  // memory would set the run's peak memory (the payload is a few percent of that).
  z_stream zs{};
  // Level 1: maps are mostly repeated free voxels, which the fastest level already squeezes.
  if (deflateInit(&zs, 1) != Z_OK) throw MapFileError(path.string() + ": cannot compress the map");
  std::string packed;
  uLong raw_crc = crc32(0L, Z_NULL, 0);
  std::string record;
  record.reserve(kBlockRecordBytes);
  const auto deflate_record = [&](int flush) {
    zs.next_in = reinterpret_cast<Bytef*>(record.data());
    zs.avail_in = static_cast<uInt>(record.size());
    int z = Z_OK;
    do {
      char chunk[1 << 14];
      zs.next_out = reinterpret_cast<Bytef*>(chunk);
      zs.avail_out = sizeof chunk;
      z = deflate(&zs, flush);
      if (z == Z_STREAM_ERROR) {
        deflateEnd(&zs);
        throw MapFileError(path.string() + ": cannot compress the map");
      }
      packed.append(chunk, sizeof chunk - zs.avail_out);
    } while (zs.avail_out == 0 || (flush == Z_FINISH && z != Z_STREAM_END));
  };
  for (const TsdfBlock* b : blocks) {
    record.clear();
    put(record, b->index.x);
    put(record, b->index.y);
    put(record, b->index.z);
    for (const TsdfVoxel& v : b->voxels) {
      put(record, v.sdf_m);
      put(record, v.weight);
      record.append(reinterpret_cast<const char*>(v.color.data()), 3);
      put(record, v.flags);
    }
    raw_crc = crc32(raw_crc, reinterpret_cast<const Bytef*>(record.data()),
                    static_cast<uInt>(record.size()));
    deflate_record(Z_NO_FLUSH);
  }
  record.clear();
  deflate_record(Z_FINISH);
  deflateEnd(&zs);

  std::string out;
  out.append(kMagic, sizeof kMagic);
  put(out, kMapFileVersion);
  put(out, c.voxel_size_m);
  put(out, c.truncation_voxels);
  put(out, c.max_weight);
  put(out, c.max_integration_range_m);
  put_vec3(out, c.bounds_m.min_m);
  put_vec3(out, c.bounds_m.max_m);
  std::uint32_t flags = 0;
  if (c.integrate_color) flags |= kFlagIntegrateColor;
  if (c.unmeasured_surfaces_are_frontier) flags |= kFlagUnmeasuredSurfacesAreFrontier;
  put(out, flags);
  put(out, static_cast<std::uint32_t>(carve.boxes.size()));
  put(out, static_cast<std::uint32_t>(carve.spheres.size()));
  for (const Aabb& b : carve.boxes) {
    put_vec3(out, b.min_m);
    put_vec3(out, b.max_m);
  }
  for (const Sphere& s : carve.spheres) {
    put_vec3(out, s.center_m);
    put(out, s.radius_m);
  }
  put(out, snapshot.integration_count());
  put(out, snapshot.stamp_s());
  put(out, static_cast<std::uint64_t>(blocks.size()));
  put(out, static_cast<std::uint64_t>(packed.size()));
  put(out, crc32_of(out.data(), out.size()));
  out += packed;
  put(out, static_cast<std::uint32_t>(raw_crc));
  write_file_atomically(path, out);
}

MapSnapshot read_map_file(const std::filesystem::path& path) {
  std::string bytes;
  try {
    bytes = read_file(path);
  } catch (const std::exception& e) {
    throw MapFileError(e.what());
  }
  Reader r(path, bytes, bytes.size());
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    r.fail("not a Vantage map file (expected the magic \"VNTGMAP\" at the start)");
  for (std::size_t i = 0; i < sizeof kMagic; ++i) r.get<char>("magic");
  const auto version = r.get<std::uint32_t>("version");
  if (version != kMapFileVersion)
    r.fail("map file format version " + std::to_string(version) + ", this build reads version " +
           std::to_string(kMapFileVersion));

  MapConfig c;
  c.voxel_size_m = r.get<double>("header");
  c.truncation_voxels = r.get<double>("header");
  c.max_weight = r.get<double>("header");
  c.max_integration_range_m = r.get<double>("header");
  c.bounds_m.min_m = r.get_vec3("header");
  c.bounds_m.max_m = r.get_vec3("header");
  const auto flags = r.get<std::uint32_t>("header");
  c.integrate_color = (flags & kFlagIntegrateColor) != 0;
  c.unmeasured_surfaces_are_frontier = (flags & kFlagUnmeasuredSurfacesAreFrontier) != 0;
  c.threads = 0;
  const auto box_count = r.get<std::uint32_t>("header");
  const auto sphere_count = r.get<std::uint32_t>("header");
  if (box_count > kMaxCarveShapes || sphere_count > kMaxCarveShapes)
    r.fail("corrupt header: " + std::to_string(box_count) + " carve boxes and " +
           std::to_string(sphere_count) + " carve spheres (at most " +
           std::to_string(kMaxCarveShapes) + " each)");
  FreeRegion carve;
  for (std::uint32_t i = 0; i < box_count; ++i) {
    Aabb b;
    b.min_m = r.get_vec3("initial carve");
    b.max_m = r.get_vec3("initial carve");
    carve.boxes.push_back(b);
  }
  for (std::uint32_t i = 0; i < sphere_count; ++i) {
    Sphere s;
    s.center_m = r.get_vec3("initial carve");
    s.radius_m = r.get<double>("initial carve");
    carve.spheres.push_back(s);
  }
  const auto integration_count = r.get<std::uint64_t>("header");
  const auto stamp_s = r.get<double>("header");
  const auto block_count = r.get<std::uint64_t>("header");
  const auto packed_size = r.get<std::uint64_t>("header");
  const std::size_t header_size = r.pos();
  const auto header_crc = r.get<std::uint32_t>("header checksum");
  if (header_crc != crc32_of(bytes.data(), header_size))
    r.fail("header checksum mismatch: the file is corrupt");
  try {
    c.validate();
  } catch (const std::exception& e) {
    r.fail(std::string("bad map header: ") + e.what());
  }

  BlockIndex min_block, max_block;
  block_range(c, min_block, max_block);
  const std::uint64_t capacity = static_cast<std::uint64_t>(max_block.x - min_block.x + 1) *
                                 static_cast<std::uint64_t>(max_block.y - min_block.y + 1) *
                                 static_cast<std::uint64_t>(max_block.z - min_block.z + 1);
  if (block_count > capacity)
    r.fail("corrupt header: " + std::to_string(block_count) + " blocks, the bounds hold " +
           std::to_string(capacity));
  const std::size_t payload_start = r.pos();
  const std::uint64_t after_header = bytes.size() - payload_start;
  if (packed_size > after_header || after_header - packed_size < sizeof(std::uint32_t))
    r.fail("truncated: the map's payload has " + std::to_string(packed_size) +
           " bytes and a checksum, the file has " + std::to_string(after_header) +
           " bytes after the header");
  if (after_header - packed_size > sizeof(std::uint32_t))
    r.fail("corrupt: " + std::to_string(after_header - packed_size - sizeof(std::uint32_t)) +
           " bytes after the end of the map");
  // zlib expands at most ~1032:1; a count that a payload this small cannot hold is corrupt (and
  // must not make us allocate for it).
  if (block_count * kBlockRecordBytes > packed_size * 1100 + 4096)
    r.fail("corrupt header: " + std::to_string(block_count) + " blocks cannot come from a " +
           std::to_string(packed_size) + "-byte payload");

  const std::size_t raw_expected = static_cast<std::size_t>(block_count) * kBlockRecordBytes;
  std::string raw(raw_expected, '\0');
  uLongf raw_size = static_cast<uLongf>(raw_expected);
  const int z = uncompress(reinterpret_cast<Bytef*>(raw.data()), &raw_size,
                           reinterpret_cast<const Bytef*>(bytes.data() + payload_start),
                           static_cast<uLong>(packed_size));
  if (z != Z_OK || raw_size != raw_expected)
    r.fail("corrupt payload: it does not decompress to " + std::to_string(block_count) +
           " blocks (zlib: " + (z == Z_OK ? "wrong size" : zError(z)) + ")");
  std::uint32_t payload_crc;
  std::memcpy(&payload_crc, bytes.data() + payload_start + packed_size, sizeof payload_crc);
  if (payload_crc != crc32_of(raw.data(), raw.size()))
    r.fail("payload checksum mismatch: the file is corrupt");

  auto layer = std::make_shared<TsdfLayer>();
  Reader p(path, raw, raw.size());
  for (std::uint64_t i = 0; i < block_count; ++i) {
    auto block = std::make_shared<TsdfBlock>();
    block->index.x = p.get<std::int32_t>("block");
    block->index.y = p.get<std::int32_t>("block");
    block->index.z = p.get<std::int32_t>("block");
    const BlockIndex& b = block->index;
    if (b.x < min_block.x || b.y < min_block.y || b.z < min_block.z || b.x > max_block.x ||
        b.y > max_block.y || b.z > max_block.z)
      p.fail("block (" + std::to_string(b.x) + ", " + std::to_string(b.y) + ", " +
             std::to_string(b.z) + ") lies outside the map's bounds");
    if (layer->find(b))
      p.fail("block (" + std::to_string(b.x) + ", " + std::to_string(b.y) + ", " +
             std::to_string(b.z) + ") is given twice");
    for (TsdfVoxel& v : block->voxels) {
      v.sdf_m = p.get<float>("voxel");
      v.weight = p.get<float>("voxel");
      for (auto& ch : v.color) ch = p.get<std::uint8_t>("voxel");
      v.flags = p.get<std::uint8_t>("voxel");
      if (!std::isfinite(v.sdf_m) || !std::isfinite(v.weight) || v.weight < 0.0f)
        p.fail("block (" + std::to_string(b.x) + ", " + std::to_string(b.y) + ", " +
               std::to_string(b.z) + ") holds a voxel with a non-finite or negative value");
    }
    layer->put(std::move(block));
  }
  return MapSnapshot(c, std::move(layer), std::move(carve), integration_count, stamp_s);
}

void check_map_matches(const std::filesystem::path& path, const MapSnapshot& loaded,
                       const MapConfig& expected) {
  const MapConfig& c = loaded.config();
  if (std::abs(c.voxel_size_m - expected.voxel_size_m) > 1e-12) {
    std::ostringstream os;
    os << path.string() << ": voxel size " << c.voxel_size_m << " m does not match the run's map ("
       << expected.voxel_size_m << " m)";
    throw MapFileError(os.str());
  }
  const bool same_bounds =
      (c.bounds_m.min_m - expected.bounds_m.min_m).cwiseAbs().maxCoeff() <= 1e-9 &&
      (c.bounds_m.max_m - expected.bounds_m.max_m).cwiseAbs().maxCoeff() <= 1e-9;
  if (!same_bounds)
    throw MapFileError(path.string() + ": bounds " + format_vec3(c.bounds_m.min_m) + " to " +
                       format_vec3(c.bounds_m.max_m) + " m do not match the run's map (" +
                       format_vec3(expected.bounds_m.min_m) + " to " +
                       format_vec3(expected.bounds_m.max_m) + " m)");
}

}  // namespace vantage::mapping
