#include "formbench/policy/safetensors.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "formbench/lib/error.h"
#include "formbench/lib/instance.h"

namespace formbench::policy {
namespace {

std::uint64_t read_u64_le(const std::string& b) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(b[static_cast<size_t>(i)]);
  return v;
}

int dtype_size(const std::string& dtype) {
  if (dtype == "F32") return 4;
  if (dtype == "F64") return 8;
  if (dtype == "F16" || dtype == "BF16") return 2;
  return 0;
}

float half_to_float(std::uint16_t h) {
  const std::uint32_t sign = (h >> 15) & 1u, exp = (h >> 10) & 0x1fu, mant = h & 0x3ffu;
  float magnitude;
  if (exp == 0) {
    magnitude = std::ldexp(static_cast<float>(mant), -24);  // subnormal
  } else if (exp == 31) {
    magnitude =
        mant ? std::numeric_limits<float>::quiet_NaN() : std::numeric_limits<float>::infinity();
  } else {
    magnitude = std::ldexp(static_cast<float>(mant | 0x400u), static_cast<int>(exp) - 25);
  }
  return sign ? -magnitude : magnitude;
}

// Little-endian decoding independent of the host's byte order.
float decode(const unsigned char* p, const std::string& dtype) {
  if (dtype == "F32") {
    std::uint32_t u = 0;
    for (int i = 3; i >= 0; --i) u = (u << 8) | p[i];
    float f;
    std::memcpy(&f, &u, 4);
    return f;
  }
  if (dtype == "F64") {
    std::uint64_t u = 0;
    for (int i = 7; i >= 0; --i) u = (u << 8) | p[i];
    double d;
    std::memcpy(&d, &u, 8);
    return static_cast<float>(d);
  }
  const std::uint16_t h = static_cast<std::uint16_t>(p[0] | (p[1] << 8));
  if (dtype == "F16") return half_to_float(h);
  const std::uint32_t u = static_cast<std::uint32_t>(h) << 16;  // BF16
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

struct Range {
  std::uint64_t begin, end;
  std::string name;
};

}  // namespace

SafetensorsFile parse_safetensors(const std::string& bytes, const std::string& source) {
  const auto fail = [&](const std::string& what) { throw InputError(source + ": " + what); };
  const auto fail_tensor = [&](const std::string& name, const std::string& what) {
    throw InputError(source + ": tensor '" + name + "': " + what);
  };
  if (bytes.size() < 8)
    fail("truncated: " + std::to_string(bytes.size()) +
         " bytes, shorter than the 8-byte header length");
  const std::uint64_t header_len = read_u64_le(bytes);
  if (header_len > bytes.size() - 8)
    fail("header length " + std::to_string(header_len) + " runs past the end of the file (" +
         std::to_string(bytes.size()) + " bytes)");
  if (header_len < 2)
    fail("header length " + std::to_string(header_len) + " is too short for a JSON object");
  nlohmann::json header;
  try {
    // lib's JSON reader: duplicate keys are refused (nlohmann keeps the last one silently).
    header = parse_json_text(
        std::string(bytes.begin() + 8, bytes.begin() + 8 + static_cast<std::ptrdiff_t>(header_len)),
        "header");
  } catch (const InputError& e) {
    fail(std::string("header is not valid JSON (") + e.what() + ")");
  }
  if (!header.is_object()) fail("header is not a JSON object");
  const std::uint64_t data_size = bytes.size() - 8 - header_len;
  const unsigned char* data = reinterpret_cast<const unsigned char*>(bytes.data()) + 8 + header_len;

  SafetensorsFile out;
  std::vector<Range> ranges;
  for (auto it = header.begin(); it != header.end(); ++it) {
    const std::string& name = it.key();
    const nlohmann::json& e = it.value();
    if (name == "__metadata__") {
      if (!e.is_object()) fail("__metadata__ is not a JSON object");
      for (auto m = e.begin(); m != e.end(); ++m) {
        if (!m.value().is_string()) fail("__metadata__ entry '" + m.key() + "' is not a string");
        out.metadata[m.key()] = m.value().get<std::string>();
      }
      continue;
    }
    if (!e.is_object()) fail_tensor(name, "header entry is not a JSON object");
    if (!e.contains("dtype") || !e["dtype"].is_string())
      fail_tensor(name, "missing or non-string dtype");
    if (!e.contains("shape") || !e["shape"].is_array())
      fail_tensor(name, "missing or non-array shape");
    if (!e.contains("data_offsets") || !e["data_offsets"].is_array() ||
        e["data_offsets"].size() != 2)
      fail_tensor(name, "data_offsets must be an array of two integers");
    Tensor t;
    t.dtype = e["dtype"].get<std::string>();
    const int size = dtype_size(t.dtype);
    if (size == 0)
      fail_tensor(name, "dtype " + t.dtype +
                            " is not a floating-point type (expected F32, F64, F16 or BF16)");
    std::uint64_t count = 1;
    for (const auto& d : e["shape"]) {
      if (!d.is_number_integer()) fail_tensor(name, "shape entries must be integers");
      // An unsigned beyond 2^63 - 1 (2^64 - 1, say) read as int64 wrapped to a "negative
      // dimension -1": it is refused for what it is.
      if (d.is_number_unsigned() && d.get<std::uint64_t>() > (std::uint64_t{1} << 40))
        fail_tensor(
            name, "dimension " + std::to_string(d.get<std::uint64_t>()) + " in shape is too large");
      const std::int64_t v = d.get<std::int64_t>();
      if (v < 0) fail_tensor(name, "negative dimension " + std::to_string(v) + " in shape");
      if (v > 0 && count > (std::uint64_t{1} << 40) / static_cast<std::uint64_t>(v))
        fail_tensor(name, "shape has too many elements");
      count *= static_cast<std::uint64_t>(v);
      t.shape.push_back(v);
    }
    for (const auto& o : e["data_offsets"])
      if (!o.is_number_integer() || (!o.is_number_unsigned() && o.get<std::int64_t>() < 0))
        fail_tensor(name, "data_offsets must be non-negative integers");
    const std::uint64_t begin = e["data_offsets"][0].get<std::uint64_t>();
    const std::uint64_t end = e["data_offsets"][1].get<std::uint64_t>();
    const std::string span = "[" + std::to_string(begin) + ", " + std::to_string(end) + "]";
    if (begin > end) fail_tensor(name, "data_offsets " + span + " are reversed");
    if (end > data_size)
      fail_tensor(name, "data_offsets " + span + " run past the end of the data (" +
                            std::to_string(data_size) + " bytes)");
    const std::uint64_t expected = count * static_cast<std::uint64_t>(size);
    if (end - begin != expected)
      fail_tensor(name, "byte range of " + std::to_string(end - begin) +
                            " bytes does not match dtype " + t.dtype + " and shape (" +
                            std::to_string(expected) + " bytes expected)");
    t.values.resize(count);
    for (std::uint64_t k = 0; k < count; ++k)
      t.values[k] = decode(data + begin + k * static_cast<std::uint64_t>(size), t.dtype);
    ranges.push_back({begin, end, name});
    out.tensors.emplace(name, std::move(t));
  }
  std::sort(ranges.begin(), ranges.end(), [](const Range& a, const Range& b) {
    return a.begin != b.begin ? a.begin < b.begin : a.end < b.end;
  });
  for (size_t k = 1; k < ranges.size(); ++k) {
    // Empty tensors occupy no bytes and cannot overlap anything.
    if (ranges[k].begin == ranges[k].end || ranges[k - 1].begin == ranges[k - 1].end) continue;
    if (ranges[k].begin < ranges[k - 1].end)
      fail_tensor(ranges[k].name, "byte range [" + std::to_string(ranges[k].begin) + ", " +
                                      std::to_string(ranges[k].end) + "] overlaps tensor '" +
                                      ranges[k - 1].name + "'");
  }
  return out;
}

SafetensorsFile read_safetensors(const std::string& path) {
  // A directory opens as an empty stream; say what it is rather than "truncated: 0 bytes".
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path + ": is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path + ": read error");
  return parse_safetensors(ss.str(), path);
}

std::string serialize_safetensors(const SafetensorsFile& file) {
  nlohmann::json header = nlohmann::json::object();
  std::string data;
  for (const auto& [name, t] : file.tensors) {
    const size_t begin = data.size();
    for (float f : t.values) {
      std::uint32_t u;
      std::memcpy(&u, &f, 4);
      for (int i = 0; i < 4; ++i) data.push_back(static_cast<char>((u >> (8 * i)) & 0xffu));
    }
    header[name] = {{"dtype", "F32"}, {"shape", t.shape}, {"data_offsets", {begin, data.size()}}};
  }
  if (!file.metadata.empty()) header["__metadata__"] = file.metadata;
  std::string h = header.dump();
  while (h.size() % 8 != 0) h.push_back(' ');
  std::string out(8, '\0');
  const std::uint64_t n = h.size();
  for (int i = 0; i < 8; ++i)
    out[static_cast<size_t>(i)] = static_cast<char>((n >> (8 * i)) & 0xffu);
  return out + h + data;
}

}  // namespace formbench::policy
