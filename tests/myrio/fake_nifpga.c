/* A stand-in for NI's libNiFpga.so, for running the myRIO binary under qemu-arm: the
 * NiFpgaDll_ functions NI's wrapper (NiFpga.c) loads that stewart_fw calls, over a register
 * file of the default personality (NiFpga_MyRio1900Fpga30), logging every call with its
 * arguments and status to $FAKE_NIFPGA_LOG, one line each.
 *
 * The offsets below are typed from NI's NiFpga_MyRio1900Fpga30.h (docs/hardware.md's table),
 * not taken from the firmware's parameters, so a test that reads this log checks the
 * firmware against NI's map.
 *
 * Behaviour, from NiFpga.h: Open with NoRun (1) loads without running and keeps the
 * registers; Reset stops the VI and puts every register back to its default; Run starts
 * it, after which SYSRDY reads true. A leg moves while its PWM compare value is non-zero
 * and one of its direction lines is high, ~660 codes/s at full duty (36 mm/s on a 200 mm,
 * 3685-code pot), and its AI code follows.
 *
 * Environment:
 *   FAKE_NIFPGA_LOG          file the calls are appended to (required)
 *   FAKE_NIFPGA_AI           six codes, "c0,c1,...,c5" (default 2000 each)
 *   FAKE_NIFPGA_DEFAULTS     "reg=value,...": register values after a reset (default 0)
 *   FAKE_NIFPGA_OPEN_STATUS  status NiFpgaDll_Open returns (default 0)
 *   FAKE_NIFPGA_SYSRDY       "never": SYSRDY stays false
 *   FAKE_NIFPGA_REVERSED     leg (0-5) whose motor turns the other way
 *   FAKE_NIFPGA_FAIL_WRITE   register whose writes of a non-zero value fail (HardwareFault)
 *   FAKE_NIFPGA_FAIL_READ    register whose reads fail (HardwareFault)
 * Built twice: with -DFAKE_WITH_INIT_FINI it also exports NiFpgaDll_Initialize and
 * NiFpgaDll_Finalize (logged if anything calls them; NI's wrapper never does). */
#include <fcntl.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

typedef int32_t Status;
typedef uint32_t Session;

enum {
  kBase = 0x18000,
  kSpan = 0x300,
  kSysRdy = 0x1801E,
  kDioAOut = 0x18196,
  kDioBOut = 0x1817E,
  kSessionId = 0x5E55,
  kInvalidParameter = -52005,
  kInvalidSession = -63195,
  kHardwareFault = -52018,
};
static const uint32_t kAi[6] = {0x18252, 0x18242, 0x1823E, 0x1823A, 0x1822E, 0x1822A};
static const uint32_t kPwmCmp[6] = {0x180FE, 0x180EA, 0x180D6, 0x180C2, 0x180AE, 0x1809A};
static const uint32_t kPwmMax[6] = {0x180EE, 0x180DA, 0x180C6, 0x180B2, 0x1809E, 0x1808A};

static pthread_mutex_t g_lock = PTHREAD_MUTEX_INITIALIZER;
static int g_log = -1;
static int g_ready = 0;
static int g_open = 0;
static int g_running = 0;
static uint32_t g_reg[kSpan];
static double g_code[6];
static double g_last_s = -1.0;

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + (double)t.tv_nsec * 1e-9;
}

static void logf_(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
static void logf_(const char* fmt, ...) {
  char line[256];
  va_list ap;
  va_start(ap, fmt);
  int n = vsnprintf(line, sizeof line - 1, fmt, ap);
  va_end(ap);
  if (n < 0) return;
  if (n > (int)sizeof line - 2) n = (int)sizeof line - 2;
  line[n++] = '\n';
  if (g_log >= 0 && write(g_log, line, (size_t)n) != n) {
    /* a test reading a short log fails on its own */
  }
}

static void set_defaults(void) {
  memset(g_reg, 0, sizeof g_reg);
  const char* d = getenv("FAKE_NIFPGA_DEFAULTS");
  while (d != NULL && *d != '\0') {
    char* end = NULL;
    const unsigned long reg = strtoul(d, &end, 0);
    if (end == NULL || *end != '=') break;
    const unsigned long value = strtoul(end + 1, &end, 0);
    if (reg >= kBase && reg < kBase + kSpan) g_reg[reg - kBase] = (uint32_t)value;
    d = (*end == ',') ? end + 1 : end;
  }
}

static void setup(void) {
  if (g_ready) return;
  g_ready = 1;
  const char* path = getenv("FAKE_NIFPGA_LOG");
  if (path != NULL) g_log = open(path, O_WRONLY | O_CREAT | O_APPEND, 0644);
  for (int i = 0; i < 6; ++i) g_code[i] = 2000.0;
  const char* ai = getenv("FAKE_NIFPGA_AI");
  for (int i = 0; ai != NULL && i < 6; ++i) {
    char* end = NULL;
    g_code[i] = (double)strtol(ai, &end, 0);
    ai = (end != NULL && *end == ',') ? end + 1 : NULL;
  }
  set_defaults();
}

static uint32_t* reg_of(uint32_t reg) { return reg >= kBase && reg < kBase + kSpan ? &g_reg[reg - kBase] : NULL; }

/* The legs move by what the outputs did since the last call. */
static void advance(void) {
  const double t = now_s();
  const double dt = g_last_s < 0.0 ? 0.0 : t - g_last_s;
  g_last_s = t;
  if (!g_running) return;
  const char* rev = getenv("FAKE_NIFPGA_REVERSED");
  const int reversed = rev != NULL ? atoi(rev) : -1;
  for (int i = 0; i < 6; ++i) {
    const uint32_t dio = *reg_of(i < 3 ? kDioAOut : kDioBOut);
    const int bit = 2 * (i % 3);
    const int dir = (int)((dio >> bit) & 1U) - (int)((dio >> (bit + 1)) & 1U);
    if (dir == 0) continue;
    const double duty = (double)*reg_of(kPwmCmp[i]) / ((double)*reg_of(kPwmMax[i]) + 1.0);
    /* A pot moves within its track (codes 100-4090); one set outside it (a broken pot, an
     * AI code past the converter's top) stays there. */
    const double lo = g_code[i] < 100.0 ? g_code[i] : 100.0, hi = g_code[i] > 4090.0 ? g_code[i] : 4090.0;
    double v = g_code[i] + (i == reversed ? -1 : 1) * dir * duty * 660.0 * dt;
    if (v < lo) v = lo;
    if (v > hi) v = hi;
    g_code[i] = v;
  }
}

static Status begin(Session s) {
  pthread_mutex_lock(&g_lock);
  setup();
  advance();
  return (g_open && s == kSessionId) ? 0 : kInvalidSession;
}
static Status end(Status s) {
  pthread_mutex_unlock(&g_lock);
  return s;
}

#ifdef FAKE_WITH_INIT_FINI
Status NiFpgaDll_Initialize(void) {
  pthread_mutex_lock(&g_lock);
  setup();
  logf_("Initialize -> 0");
  return end(0);
}
Status NiFpgaDll_Finalize(void) {
  pthread_mutex_lock(&g_lock);
  setup();
  logf_("Finalize -> 0");
  return end(0);
}
#endif

Status NiFpgaDll_Open(const char* bitfile, const char* signature, const char* resource, uint32_t attribute,
                      Session* session) {
  pthread_mutex_lock(&g_lock);
  setup();
  const char* forced = getenv("FAKE_NIFPGA_OPEN_STATUS");
  const Status s = forced != NULL ? (Status)atoi(forced) : 0;
  if (s >= 0) {
    g_open = 1;
    /* Without NoRun the VI starts at once (NiFpga.h); with it, a running VI keeps running. */
    if ((attribute & 1U) == 0) g_running = 1;
    if (session != NULL) *session = kSessionId;
  }
  logf_("Open bitfile=%s signature=%s resource=%s attribute=%u -> %d", bitfile ? bitfile : "(null)",
        signature ? signature : "(null)", resource ? resource : "(null)", (unsigned)attribute, (int)s);
  return end(s);
}

Status NiFpgaDll_Close(Session session, uint32_t attribute) {
  Status s = begin(session);
  if (s == 0) {
    g_open = 0;
    /* attribute 0: the last session resets the VI */
    if ((attribute & 1U) == 0) {
      g_running = 0;
      set_defaults();
    }
  }
  logf_("Close attribute=%u -> %d", (unsigned)attribute, (int)s);
  return end(s);
}

Status NiFpgaDll_Reset(Session session) {
  Status s = begin(session);
  if (s == 0) {
    g_running = 0;
    set_defaults();
  }
  logf_("Reset -> %d", (int)s);
  return end(s);
}

Status NiFpgaDll_Run(Session session, uint32_t attribute) {
  Status s = begin(session);
  if (s == 0) {
    if (g_running) s = -61003;
    g_running = 1;
  }
  logf_("Run attribute=%u -> %d", (unsigned)attribute, (int)s);
  return end(s);
}

Status NiFpgaDll_Abort(Session session) {
  Status s = begin(session);
  if (s == 0) g_running = 0;
  logf_("Abort -> %d", (int)s);
  return end(s);
}

static Status read_reg(Session session, uint32_t reg, uint32_t* v, const char* what) {
  Status s = begin(session);
  uint32_t* r = reg_of(reg);
  if (s == 0 && r == NULL) s = kInvalidParameter;
  const char* fail = getenv("FAKE_NIFPGA_FAIL_READ");
  if (s == 0 && fail != NULL && strtoul(fail, NULL, 0) == reg) s = kHardwareFault;
  if (s == 0) {
    *v = *r;
    for (int i = 0; i < 6; ++i) {
      if (reg == kAi[i]) *v = (uint32_t)(g_code[i] + 0.5);
    }
    if (reg == kSysRdy) {
      const char* never = getenv("FAKE_NIFPGA_SYSRDY");
      *v = g_running && !(never != NULL && strcmp(never, "never") == 0);
    }
  }
  logf_("%s 0x%05X -> %d value=0x%X", what, (unsigned)reg, (int)s, s == 0 ? (unsigned)*v : 0U);
  return end(s);
}

static Status write_reg(Session session, uint32_t reg, uint32_t v, const char* what) {
  Status s = begin(session);
  uint32_t* r = reg_of(reg);
  if (s == 0 && r == NULL) s = kInvalidParameter;
  const char* fail = getenv("FAKE_NIFPGA_FAIL_WRITE");
  if (s == 0 && fail != NULL && strtoul(fail, NULL, 0) == reg && v != 0) s = kHardwareFault;
  if (s == 0) *r = v;
  logf_("%s 0x%05X 0x%X -> %d", what, (unsigned)reg, (unsigned)v, (int)s);
  return end(s);
}

Status NiFpgaDll_ReadBool(Session session, uint32_t reg, uint8_t* value) {
  uint32_t v = 0;
  const Status s = read_reg(session, reg, &v, "ReadBool");
  if (s == 0 && value != NULL) *value = v != 0;
  return s;
}
Status NiFpgaDll_ReadU8(Session session, uint32_t reg, uint8_t* value) {
  uint32_t v = 0;
  const Status s = read_reg(session, reg, &v, "ReadU8");
  if (s == 0 && value != NULL) *value = (uint8_t)v;
  return s;
}
Status NiFpgaDll_ReadU16(Session session, uint32_t reg, uint16_t* value) {
  uint32_t v = 0;
  const Status s = read_reg(session, reg, &v, "ReadU16");
  if (s == 0 && value != NULL) *value = (uint16_t)v;
  return s;
}
Status NiFpgaDll_WriteBool(Session session, uint32_t reg, uint8_t value) {
  return write_reg(session, reg, value != 0, "WriteBool");
}
Status NiFpgaDll_WriteU8(Session session, uint32_t reg, uint8_t value) { return write_reg(session, reg, value, "WriteU8"); }
Status NiFpgaDll_WriteU16(Session session, uint32_t reg, uint16_t value) {
  return write_reg(session, reg, value, "WriteU16");
}
