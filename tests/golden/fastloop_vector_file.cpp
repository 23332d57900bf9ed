#include "fastloop_vector_file.hpp"

#include <cinttypes>
#include <cstdint>
#include <cstdlib>

namespace stewart::golden {

using namespace fastloop;

void write_fast_vector(std::FILE* f, const FastVector& v) {
  std::fprintf(f, "%d %ld %d %d", v.scenario, v.tick, v.run ? 1 : 0, v.clear ? 1 : 0);
  for (int i = 0; i < kChannels; ++i) std::fprintf(f, " %u", static_cast<unsigned>(v.in.adc_code[i]));
  std::fprintf(f, " %d", v.in.has_setpoint ? 1 : 0);
  if (v.in.has_setpoint) {
    for (int i = 0; i < kChannels; ++i) std::fprintf(f, " %" PRId64, v.in.setpoint.target[i].raw());
    for (int i = 0; i < kChannels; ++i) std::fprintf(f, " %" PRId64, v.in.setpoint.rate[i].raw());
    for (int i = 0; i < kChannels; ++i) std::fprintf(f, " %" PRId64, v.in.setpoint.duty_ff[i].raw());
  }
  const FastOutputs& o = v.out;
  std::fprintf(f, " |");
  for (int i = 0; i < kChannels; ++i) std::fprintf(f, " %" PRId64, o.duty[i].raw());
  for (int i = 0; i < kChannels; ++i) std::fprintf(f, " %" PRId64, o.position[i].raw());
  for (int i = 0; i < kChannels; ++i) std::fprintf(f, " %" PRId64, o.velocity[i].raw());
  for (int i = 0; i < kChannels; ++i) std::fprintf(f, " %" PRId64, o.reference[i].raw());
  std::fprintf(f, " %u %u %u %u %u %u %u %u\n", static_cast<unsigned>(o.invalid_code),
               static_cast<unsigned>(o.open_pot), static_cast<unsigned>(o.tracking), o.stale_setpoint ? 1U : 0U,
               static_cast<unsigned>(o.saturated), static_cast<unsigned>(o.soft_limited),
               static_cast<unsigned>(o.primed), static_cast<unsigned>(o.holding));
}

bool same_outputs(const FastOutputs& a, const FastOutputs& b) {
  for (int i = 0; i < kChannels; ++i) {
    if (a.duty[i].raw() != b.duty[i].raw() || a.position[i].raw() != b.position[i].raw() ||
        a.velocity[i].raw() != b.velocity[i].raw() || a.reference[i].raw() != b.reference[i].raw()) {
      return false;
    }
  }
  return a.invalid_code == b.invalid_code && a.open_pot == b.open_pot && a.tracking == b.tracking &&
         a.stale_setpoint == b.stale_setpoint && a.saturated == b.saturated && a.soft_limited == b.soft_limited &&
         a.primed == b.primed && a.holding == b.holding;
}

namespace {

bool read_int(const char*& p, long long& v) {
  char* end = nullptr;
  v = std::strtoll(p, &end, 10);
  if (end == p) return false;
  p = end;
  return true;
}

// A flag field holds a bit mask of the six channels (or, for stale, 0 or 1).
bool read_mask(const char*& p, std::uint8_t& v, long long max) {
  long long x = 0;
  if (!read_int(p, x) || x < 0 || x > max) return false;
  v = static_cast<std::uint8_t>(x);
  return true;
}

template <class T>
bool read_raw(const char*& p, T& v) {
  long long x = 0;
  if (!read_int(p, x) || x < T::min_raw || x > T::max_raw) return false;
  v = T::from_raw(x);
  return true;
}

bool read_inputs(const char*& p, FastVector& v) {
  long long sc = 0, tick = 0, run = 0, clear = 0, has = 0, code = 0;
  if (!read_int(p, sc) || !read_int(p, tick) || !read_int(p, run) || !read_int(p, clear)) return false;
  if (sc < 0 || sc > 1000 || tick < 0 || (run != 0 && run != 1) || (clear != 0 && clear != 1)) return false;
  v.scenario = static_cast<int>(sc);
  v.tick = static_cast<long>(tick);
  v.run = run != 0;
  v.clear = clear != 0;
  v.in = FastInputs{};
  for (int i = 0; i < kChannels; ++i) {
    if (!read_int(p, code) || code < 0 || code > 0xFFFF) return false;
    v.in.adc_code[i] = static_cast<std::uint16_t>(code);
  }
  if (!read_int(p, has) || (has != 0 && has != 1)) return false;
  v.in.has_setpoint = has != 0;
  for (int i = 0; v.in.has_setpoint && i < kChannels; ++i) {
    if (!read_raw(p, v.in.setpoint.target[i])) return false;
  }
  for (int i = 0; v.in.has_setpoint && i < kChannels; ++i) {
    if (!read_raw(p, v.in.setpoint.rate[i])) return false;
  }
  for (int i = 0; v.in.has_setpoint && i < kChannels; ++i) {
    if (!read_raw(p, v.in.setpoint.duty_ff[i])) return false;
  }
  while (*p == ' ') ++p;
  if (*p != '|') return false;
  ++p;
  return true;
}

bool read_outputs(const char*& p, FastOutputs& o) {
  o = FastOutputs{};
  for (int i = 0; i < kChannels; ++i) {
    if (!read_raw(p, o.duty[i])) return false;
  }
  for (int i = 0; i < kChannels; ++i) {
    if (!read_raw(p, o.position[i])) return false;
  }
  for (int i = 0; i < kChannels; ++i) {
    if (!read_raw(p, o.velocity[i])) return false;
  }
  for (int i = 0; i < kChannels; ++i) {
    if (!read_raw(p, o.reference[i])) return false;
  }
  std::uint8_t stale = 0;
  const bool ok = read_mask(p, o.invalid_code, 0x3F) && read_mask(p, o.open_pot, 0x3F) &&
                  read_mask(p, o.tracking, 0x3F) && read_mask(p, stale, 1) && read_mask(p, o.saturated, 0x3F) &&
                  read_mask(p, o.soft_limited, 0x3F) && read_mask(p, o.primed, 0x3F) && read_mask(p, o.holding, 0x3F);
  o.stale_setpoint = stale != 0;
  if (!ok) return false;
  while (*p == ' ' || *p == '\r') ++p;
  return *p == '\n' || *p == '\0';
}

}  // namespace

FastVectorReader::FastVectorReader(const char* path) : file_(std::fopen(path, "r")), path_(path) {
  if (file_ == nullptr) std::snprintf(what_, sizeof what_, "cannot open %s", path);
}

FastVectorReader::~FastVectorReader() {
  if (file_ != nullptr) std::fclose(file_);
}

FastVectorReader::Next FastVectorReader::next(FastVector& v) {
  static char line[4096];
  if (file_ == nullptr) return Next::kMalformed;
  while (std::fgets(line, sizeof line, file_) != nullptr) {
    ++line_no_;
    if (line[0] == '#' || line[0] == '\n') continue;
    const char* p = line;
    if (!read_inputs(p, v)) {
      std::snprintf(what_, sizeof what_, "%s:%ld: malformed inputs", path_, line_no_);
      return Next::kMalformed;
    }
    if (!read_outputs(p, v.out)) {
      std::snprintf(what_, sizeof what_, "%s:%ld: malformed outputs", path_, line_no_);
      return Next::kMalformed;
    }
    return Next::kVector;
  }
  return Next::kEnd;
}

}  // namespace stewart::golden
