#pragma once
// Width and height of a PNG file, from its IHDR chunk (bytes 16..23, big endian); {0, 0} if the
// file is not a PNG. Shared by the figure tests of io/ and apps/.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <utility>

namespace awefarm::testing {

inline std::pair<std::uint32_t, std::uint32_t> png_size(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  unsigned char h[24] = {};
  in.read(reinterpret_cast<char*>(h), 24);
  if (h[1] != 'P' || h[2] != 'N' || h[3] != 'G') return {0, 0};
  auto be = [&](int o) {
    return (std::uint32_t(h[o]) << 24) | (std::uint32_t(h[o + 1]) << 16) |
           (std::uint32_t(h[o + 2]) << 8) | std::uint32_t(h[o + 3]);
  };
  return {be(16), be(20)};
}

}  // namespace awefarm::testing
