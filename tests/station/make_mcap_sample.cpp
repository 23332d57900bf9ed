// Writes the MCAP file the independent-reader test reads (tools/node/mcap_check.mjs): 500
// JSON messages on a channel with a JSON schema and 250 raw ones on a channel without, in
// chunks of 4 KiB.
#include <cstdio>
#include <string>

#include "record/mcap_writer.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_mcap_sample FILE.mcap\n");
    return 2;
  }
  stewart::record::McapWriter w;
  if (!w.open(argv[1], "", "stewart make_mcap_sample", 4096)) {
    std::fprintf(stderr, "make_mcap_sample: %s\n", w.error().c_str());
    return 1;
  }
  const std::uint16_t schema = w.add_schema("stewart.Sample", "jsonschema", R"({"type":"object"})");
  const std::uint16_t json = w.add_channel(schema, "/sample/json", "json", {{"rate_hz", "100"}});
  const std::uint16_t raw = w.add_channel(0, "/sample/raw", "", {});
  for (std::uint32_t k = 0; k < 500; ++k) {
    const std::uint64_t t = 1'000'000'000ULL + k * 10'000'000ULL;
    w.write(json, k, t, t / 2, "{\"seq\":" + std::to_string(k) + "}");
    if (k % 2 == 0) {
      const std::uint8_t bytes[3] = {1, 2, static_cast<std::uint8_t>(k)};
      w.write(raw, k / 2, t + 1, t + 1, bytes, sizeof bytes);
    }
  }
  if (!w.close()) {
    std::fprintf(stderr, "make_mcap_sample: %s\n", w.error().c_str());
    return 1;
  }
  return 0;
}
