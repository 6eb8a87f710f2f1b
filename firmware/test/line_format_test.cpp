// Host test of the sketches' line formatting (hc_line.h, tof_line.h): prints, for a table of inputs,
// "<inputs>\t<line>" so bridge/tests/firmware.rs can parse each line with cobotsense's own serial parser
// and compare it with the inputs; checks the too-small-buffer case itself (exit status 1 on failure).
#include <stdio.h>
#include <string.h>

#include "../hcsr04_pair/hc_line.h"
#include "../tof_board/tof_line.h"

static int failures = 0;

static void expect(bool ok, const char *what) {
  if (!ok) {
    fprintf(stderr, "FAILED: %s\n", what);
    failures++;
  }
}

int main() {
  char line[96];
  const uint32_t hc[][3] = {
      {0, 0, 0}, {1, 2971, 2971}, {2, 583, 0}, {3, 0, 23300}, {4294967295u, 25000, 24999}};
  for (const auto &row : hc) {
    size_t n = format_hc_line(line, sizeof line, row[0], row[1], row[2]);
    expect(n == strlen(line) && n > 0, "HC length");
    printf("HC %lu %lu %lu\t%s\n", (unsigned long)row[0], (unsigned long)row[1], (unsigned long)row[2], line);
  }
  const uint16_t tof[][9] = {
      {0, 0, 0, 0, 0, 0, 0, 0, 0},
      {18230, 18120, 18140, 18100, 18090, 18200, 18170, 18290, 18050},
      {1, 2, 3, 7, 8, 9, 15, 16, 17},
      {65535, 65535, 65535, 65535, 65535, 65535, 65535, 65535, 65535},
  };
  uint32_t seq = 0;
  for (const auto &row : tof) {
    size_t n = format_tof_line(line, sizeof line, seq, row);
    expect(n == strlen(line) && n > 0, "TOF length");
    printf("TOF %lu", (unsigned long)seq);
    for (uint16_t ticks : row) {
      printf(" %u", (unsigned)ticks);
    }
    printf("\t%s\n", line);
    seq += 1000000;
  }
  // A buffer too small gives 0, never a cut line.
  char small[12];
  expect(format_hc_line(small, sizeof small, 4294967295u, 25000, 25000) == 0, "HC overflow");
  expect(format_tof_line(line, 20, 1, tof[1]) == 0, "TOF overflow");
  expect(format_hc_line(small, sizeof small, 1, 2, 3) == 8 && strcmp(small, "HC,1,2,3") == 0, "HC small fits");
  return failures == 0 ? 0 : 1;
}
