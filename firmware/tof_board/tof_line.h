// One TOF board line of the cobotsense serial protocol (docs/serial-protocol.md):
//   TOF,<seq>,<t11>,<t12>,<t13>,<t21>,...,<t33>   times of flight in µs with two decimals, 0 = no edge
// from Timer1 ticks (16 per µs on a 16 MHz Uno), formatted with integers only (AVR's printf has no
// floats). Plain C++ with no Arduino API, so the host test (firmware/test/) compiles and checks it.
#ifndef COBOTSENSE_TOF_LINE_H
#define COBOTSENSE_TOF_LINE_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

// Timer1 ticks per µs (no prescaler at 16 MHz).
#define TOF_TICKS_PER_US 16u

// Writes the line (no line ending) into `out`; its length, or 0 when it does not fit in `size`.
// `ticks[i * 3 + j]` is emitter i -> receiver j; 0 = no edge seen.
static inline size_t format_tof_line(char *out, size_t size, uint32_t seq, const uint16_t ticks[9]) {
  int n = snprintf(out, size, "TOF,%lu", (unsigned long)seq);
  if (n <= 0 || (size_t)n >= size) {
    return 0;
  }
  size_t used = (size_t)n;
  for (uint8_t k = 0; k < 9; k++) {
    // Hundredths of a µs, rounded half up.
    uint32_t hundredths = ((uint32_t)ticks[k] * 100u + TOF_TICKS_PER_US / 2u) / TOF_TICKS_PER_US;
    n = snprintf(out + used, size - used, ",%lu.%02lu", (unsigned long)(hundredths / 100u),
                 (unsigned long)(hundredths % 100u));
    if (n <= 0 || (size_t)n >= size - used) {
      return 0;
    }
    used += (size_t)n;
  }
  return used;
}

#endif
