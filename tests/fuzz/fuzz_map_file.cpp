// Fuzz target: a map file (map.vmap, object_modeling.background_map), as read_map_file reads it.
// Contract: a snapshot whose config validates, or MapFileError with one line.
//
// Two kinds of input:
//   - one that starts with the magic is the file as it is: what a corrupt file does, though the
//     checksums stop most mutations at the header;
//   - any other is a file's fields: InputSplitter parts (the header after the magic, without its
//     last field) and the rest (the uncompressed payload). The target writes the payload's size,
//     compresses it and computes both checksums, so that mutated counts, bounds and blocks reach
//     the parser behind them.
#include <zlib.h>

#include <cstring>

#include "fuzz_support.hpp"
#include "vantage/mapping/map_file.hpp"

namespace {

constexpr char kMagic[] = {'V', 'N', 'T', 'G', 'M', 'A', 'P', '\n'};

template <class T>
void append(std::string& out, T v) {
  char b[sizeof v];
  std::memcpy(b, &v, sizeof v);  // little-endian hosts only, as the format
  out.append(b, sizeof v);
}

std::uint32_t crc_of(const std::string& s) {
  return static_cast<std::uint32_t>(crc32(
      crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(s.data()), static_cast<uInt>(s.size())));
}

// The file whose header fields and uncompressed payload the input gives (see the file comment).
std::string file_of_fields(const std::uint8_t* data, std::size_t size) {
  vantage::fuzz::InputSplitter in(data, size);
  const std::vector<std::uint8_t> header = in.take_part();
  const std::vector<std::uint8_t> payload = in.take_rest();
  const std::string raw(payload.begin(), payload.end());
  uLongf packed_size = compressBound(static_cast<uLong>(raw.size()));
  std::string packed(packed_size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(packed.data()), &packed_size,
                reinterpret_cast<const Bytef*>(raw.data()), static_cast<uLong>(raw.size()),
                1) != Z_OK)
    return {};
  packed.resize(packed_size);
  std::string file(kMagic, sizeof kMagic);
  file.append(header.begin(), header.end());
  append(file, static_cast<std::uint64_t>(packed.size()));
  append(file, crc_of(file));
  file += packed;
  append(file, crc_of(raw));
  return file;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace vantage;
  const bool whole_file = size >= sizeof kMagic && std::memcmp(data, kMagic, sizeof kMagic) == 0;
  const std::string bytes = whole_file ? std::string(reinterpret_cast<const char*>(data), size)
                                       : file_of_fields(data, size);
  const auto path = fuzz::scratch_file(bytes, ".vmap");
  fuzz::expect_value_or<mapping::MapFileError>(
      [&] {
        const mapping::MapSnapshot snapshot = mapping::read_map_file(path);
        mapping::MapConfig c = snapshot.config();
        c.threads = 1;
        c.validate();
      },
      "map file");
  return 0;
}
