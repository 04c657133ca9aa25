// formbench's own reader and writer of the safetensors format (SPEC §5): an 8-byte
// little-endian header length, a JSON header naming every tensor's dtype, shape and byte range,
// then the raw little-endian data. Written from the format's description so that formbench
// needs neither Python nor the safetensors package at run time.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace formbench::policy {

// One tensor, converted to float32 (the actor's arithmetic type) whatever its stored float type.
struct Tensor {
  std::string dtype;  // the stored dtype: "F32", "F64", "F16" or "BF16"
  std::vector<std::int64_t> shape;
  std::vector<float> values;  // row-major, product(shape) entries
};

// A parsed safetensors file: its tensors by name and the string map of `__metadata__`.
struct SafetensorsFile {
  std::map<std::string, Tensor> tensors;
  std::map<std::string, std::string> metadata;
};

// Parses the bytes of a safetensors file. Every header length, JSON field, dtype, shape and
// data offset is checked against the file: a truncated file, a header length past the end, a
// non-object header, an unknown or non-float dtype, a negative dimension, offsets out of range,
// a byte range whose size does not match dtype and shape, or two tensors whose byte ranges
// overlap throw InputError("<source>: tensor '<name>': <problem>") (or without the tensor part
// for problems of the file as a whole).
SafetensorsFile parse_safetensors(const std::string& bytes, const std::string& source);

// Reads and parses a safetensors file; throws InputError naming path when it cannot be read.
SafetensorsFile read_safetensors(const std::string& path);

// Serialises float32 tensors (dtype is ignored: always written as F32) and metadata into the
// bytes of a safetensors file, tensors laid out contiguously in name order and the header padded
// with spaces to a multiple of 8 bytes as the reference implementation does.
std::string serialize_safetensors(const SafetensorsFile& file);

}  // namespace formbench::policy
