// The safetensors reader and the weights file checks: valid files round-trip; every kind of
// corruption is an InputError naming the tensor and the problem, and exit code 2 from the CLI.
#include "formbench/policy/safetensors.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstring>
#include <string>

#include "formbench/lib/error.h"
#include "formbench/policy/policy_file.h"
#include "test_helpers.h"

namespace formbench::policy {
namespace {

using test_helpers::CommandResult;
using test_helpers::fixture_path_for_test;
using test_helpers::run_command_for_test;

SafetensorsFile small_policy_file(int n_agents, int in_dim) {
  SafetensorsFile f;
  f.tensors["layers.0.weight"] = {
      "F32", {3, in_dim}, std::vector<float>(3 * static_cast<size_t>(in_dim), 0.25f)};
  f.tensors["layers.0.bias"] = {"F32", {3}, {0.1f, -0.2f, 0.3f}};
  f.tensors["layers.1.weight"] = {"F32", {4, 3}, std::vector<float>(12, -0.5f)};
  f.tensors["layers.1.bias"] = {"F32", {4}, {1, 2, 3, 4}};
  f.metadata["n_agents"] = std::to_string(n_agents);
  f.metadata["activation"] = "relu";
  return f;
}

// Builds raw bytes from a header JSON text and a data blob.
std::string raw_file(const std::string& header, const std::string& data) {
  std::string out(8, '\0');
  const std::uint64_t n = header.size();
  for (int i = 0; i < 8; ++i)
    out[static_cast<size_t>(i)] = static_cast<char>((n >> (8 * i)) & 0xff);
  return out + header + data;
}

TEST(Safetensors, RoundTripKeepsValuesShapesAndMetadata) {
  const SafetensorsFile f = small_policy_file(3, 36);
  const std::string bytes = serialize_safetensors(f);
  // Layout of the format: 8-byte little-endian header length, header padded to 8 bytes.
  std::uint64_t n = 0;
  for (int i = 7; i >= 0; --i)
    n = (n << 8) | static_cast<unsigned char>(bytes[static_cast<size_t>(i)]);
  EXPECT_EQ(n % 8, 0u);
  EXPECT_EQ(bytes.size(), 8 + n + 4 * (3 * 36 + 3 + 12 + 4));
  const SafetensorsFile g = parse_safetensors(bytes, "mem");
  ASSERT_EQ(g.tensors.size(), 4u);
  EXPECT_EQ(g.tensors.at("layers.0.weight").shape, (std::vector<std::int64_t>{3, 36}));
  EXPECT_EQ(g.tensors.at("layers.1.bias").values, (std::vector<float>{1, 2, 3, 4}));
  EXPECT_EQ(g.metadata.at("n_agents"), "3");
}

TEST(Safetensors, DecodesF64F16AndBF16) {
  std::string data;
  const double d = -1.5;
  data.append(reinterpret_cast<const char*>(&d), 8);
  const unsigned char half[2] = {0x00, 0x3c};  // 1.0 in IEEE half
  data.append(reinterpret_cast<const char*>(half), 2);
  const unsigned char bf[2] = {0x40, 0x40};  // 3.0 in bfloat16
  data.append(reinterpret_cast<const char*>(bf), 2);
  const std::string h =
      R"({"a":{"dtype":"F64","shape":[1],"data_offsets":[0,8]},"b":{"dtype":"F16","shape":[1],"data_offsets":[8,10]},"c":{"dtype":"BF16","shape":[],"data_offsets":[10,12]}})";
  const SafetensorsFile f = parse_safetensors(raw_file(h, data), "mem");
  EXPECT_EQ(f.tensors.at("a").values[0], -1.5f);
  EXPECT_EQ(f.tensors.at("b").values[0], 1.0f);
  EXPECT_EQ(f.tensors.at("c").values[0], 3.0f);
}

TEST(Safetensors, CorruptionsNameTheTensorAndTheProblem) {
  const std::string good = serialize_safetensors(small_policy_file(3, 36));
  EXPECT_THROW_MSG(parse_safetensors(good.substr(0, 5), "f"), InputError, "truncated");
  EXPECT_THROW_MSG(parse_safetensors(good.substr(0, good.size() - 3), "f"), InputError,
                   "run past the end of the data");
  std::string long_header = good;
  long_header[5] = '\x01';  // header length of about 2^40
  EXPECT_THROW_MSG(parse_safetensors(long_header, "f"), InputError, "header length");
  EXPECT_THROW_MSG(parse_safetensors(raw_file("{not json", ""), "f"), InputError, "not valid JSON");
  EXPECT_THROW_MSG(parse_safetensors(raw_file("[1,2]", ""), "f"), InputError, "not a JSON object");
  const std::string data(32, '\0');
  EXPECT_THROW_MSG(
      parse_safetensors(
          raw_file(
              R"({"w":{"dtype":"F32","shape":[4],"data_offsets":[0,16]},"v":{"dtype":"F32","shape":[4],"data_offsets":[8,24]}})",
              data),
          "f"),
      InputError, "tensor 'v': byte range [8, 24] overlaps tensor 'w'");
  EXPECT_THROW_MSG(
      parse_safetensors(
          raw_file(R"({"w":{"dtype":"F32","shape":[4],"data_offsets":[24,40]}})", data), "f"),
      InputError, "tensor 'w': data_offsets [24, 40] run past the end");
  EXPECT_THROW_MSG(
      parse_safetensors(
          raw_file(R"({"w":{"dtype":"I32","shape":[4],"data_offsets":[0,16]}})", data), "f"),
      InputError, "tensor 'w': dtype I32 is not a floating-point type");
  EXPECT_THROW_MSG(
      parse_safetensors(
          raw_file(R"({"w":{"dtype":"F32","shape":[5],"data_offsets":[0,16]}})", data), "f"),
      InputError, "tensor 'w': byte range of 16 bytes does not match dtype F32 and shape");
  EXPECT_THROW_MSG(
      parse_safetensors(
          raw_file(R"({"w":{"dtype":"F32","shape":[-4],"data_offsets":[0,16]}})", data), "f"),
      InputError, "tensor 'w': negative dimension");
  // 2^64 - 1 was reported as "negative dimension -1".
  EXPECT_THROW_MSG(
      parse_safetensors(
          raw_file(R"({"w":{"dtype":"F32","shape":[18446744073709551615],"data_offsets":[0,16]}})",
                   data),
          "f"),
      InputError, "tensor 'w': dimension 18446744073709551615 in shape is too large");
  // Duplicate keys in the header (nlohmann kept the last one).
  EXPECT_THROW_MSG(
      parse_safetensors(
          raw_file(R"({"w":{"dtype":"F32","shape":[4],"shape":[4],"data_offsets":[0,16]}})", data),
          "f"),
      InputError, "duplicate key \"shape\"");
  EXPECT_THROW_MSG(
      parse_safetensors(
          raw_file(R"({"w":{"dtype":"F32","shape":[4],"data_offsets":[16,0]}})", data), "f"),
      InputError, "tensor 'w': data_offsets [16, 0] are reversed");
}

TEST(Safetensors, ADirectoryIsNamedAsOne) {
  // It opened as an empty stream and was reported as "truncated: 0 bytes".
  const std::string dir = ::testing::TempDir();
  EXPECT_THROW_MSG(read_safetensors(dir), InputError, ": is a directory, not a file");
}

TEST(PolicyFile, ShapeMustMatchTheObservationDimension) {
  // N = 3 needs 3N + 27 = 36 inputs; 35 is rejected, naming the tensor.
  EXPECT_THROW_MSG(
      policy_from_safetensors(small_policy_file(3, 35), "w.safetensors"), InputError,
      "tensor 'layers.0.weight': input width 35 does not match the observation dimension 36");
  EXPECT_NO_THROW(policy_from_safetensors(small_policy_file(3, 36), "w.safetensors"));
  SafetensorsFile f = small_policy_file(3, 36);
  f.tensors["layers.1.weight"] = {"F32", {4, 2}, std::vector<float>(8, 0.f)};
  EXPECT_THROW_MSG(
      policy_from_safetensors(f, "w"), InputError,
      "tensor 'layers.1.weight': input width 2 does not match the previous layer's output 3");
  f = small_policy_file(3, 36);
  f.tensors["layers.5.weight"] = {"F32", {4, 2}, std::vector<float>(8, 0.f)};
  EXPECT_THROW_MSG(policy_from_safetensors(f, "w"), InputError,
                   "tensor 'layers.5.weight': unexpected");
  f = small_policy_file(3, 36);
  f.metadata["hidden_sizes"] = "[5]";
  EXPECT_THROW_MSG(policy_from_safetensors(f, "w"), InputError, "hidden_sizes [5] does not match");
  // 2^32 + 3 was read as 3 (get<int> wraps) and
  // matched the 3-wide layer.
  f.metadata["hidden_sizes"] = "[4294967299]";
  EXPECT_THROW_MSG(policy_from_safetensors(f, "w"), InputError,
                   "hidden_sizes holds a non-integer or out-of-range entry");
  // An action range so large that the float actions overflow (they printed as null).
  f = small_policy_file(3, 36);
  f.metadata["u_range"] = "1e300";
  EXPECT_THROW_MSG(policy_from_safetensors(f, "w"), InputError,
                   "w: __metadata__ u_range '1e300' is not a number in (0, 1000");
  f = small_policy_file(3, 36);
  f.metadata.erase("n_agents");
  EXPECT_THROW_MSG(policy_from_safetensors(f, "w"), InputError, "lacks 'n_agents'");
  // Without activation metadata the file used to run silently as ReLU.
  f = small_policy_file(3, 36);
  f.metadata.erase("activation");
  EXPECT_THROW_MSG(policy_from_safetensors(f, "w"), InputError,
                   "w: __metadata__ lacks 'activation'");
}

TEST(PolicyFile, CliRejectsCorruptWeightsWithExitCode2) {
  const std::string good = test_helpers::read_text_file_for_test(
      fixture_path_for_test("actor_2x16_tanh_n3.safetensors"));
  ASSERT_GT(good.size(), 100u);
  const std::string dir = ::testing::TempDir();
  const std::string obs = dir + "policy_obs_3_" + std::to_string(::getpid()) + ".json";
  {
    std::ofstream o(obs);
    o << "{\"obs\": [[";
    for (int k = 0; k < 36; ++k) o << (k ? "," : "") << 0.1 * k;
    o << "]]}";
  }
  // Truncated data section.
  const std::string truncated = dir + "policy_truncated.safetensors";
  std::ofstream(truncated, std::ios::binary) << good.substr(0, good.size() - 10);
  CommandResult r = run_command_for_test(std::string(FORMBENCH_BINARY) + " act --policy " +
                                         truncated + " --obs " + obs + " --format json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("policy_truncated.safetensors: tensor '"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("run past the end of the data"), std::string::npos) << r.err;
  // Wrong dtype: rewrite F32 as I32 for the first tensor in the header.
  std::string bad = good;
  const size_t at = bad.find("\"F32\"");
  ASSERT_NE(at, std::string::npos);
  bad.replace(at, 5, "\"I32\"");
  const std::string wrong = dir + "policy_dtype.safetensors";
  std::ofstream(wrong, std::ios::binary) << bad;
  r = run_command_for_test(std::string(FORMBENCH_BINARY) + " act --policy " + wrong + " --obs " +
                           obs);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("dtype I32 is not a floating-point type"), std::string::npos) << r.err;
  // And the good file works.
  r = run_command_for_test(std::string(FORMBENCH_BINARY) + " act --policy " +
                           fixture_path_for_test("actor_2x16_tanh_n3.safetensors") + " --obs " +
                           obs + " --format json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"actions\""), std::string::npos);
}

// Observations the float32 actor cannot represent printed null actions with exit 0, and an
// empty "obs" printed no actions; both are bad input.
TEST(PolicyFile, CliActRejectsObservationsBeyondFloatRangeAndEmptyObs) {
  const std::string dir = ::testing::TempDir();
  const std::string weights = fixture_path_for_test("actor_2x16_tanh_n3.safetensors");
  const auto act = [&](const std::string& name, const std::string& obs_json) {
    const std::string obs = dir + std::to_string(::getpid()) + "_" + name;
    std::ofstream(obs) << obs_json;
    return run_command_for_test(std::string(FORMBENCH_BINARY) + " act --policy " + weights +
                                " --obs " + obs + " --format json");
  };
  std::string row;
  for (int k = 0; k < 36; ++k) row += std::string(k ? "," : "") + (k == 5 ? "1e300" : "0.1");
  CommandResult r = act("policy_obs_huge.json", "{\"obs\": [[" + row + "]]}");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("policy_obs_huge.json: row 0 holds a non-numeric value or one beyond float"),
            std::string::npos)
      << r.err;
  r = act("policy_obs_empty.json", "{\"obs\": []}");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("policy_obs_empty.json: \"obs\" has no rows"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace formbench::policy
