// One HC-SR04 pair line of the cobotsense serial protocol (docs/serial-protocol.md):
//   HC,<seq>,<t1_us>,<t2_us>        echo times in µs, 0 = no echo
// Plain C++ with no Arduino API, so the host test (firmware/test/) compiles and checks it.
#ifndef COBOTSENSE_HC_LINE_H
#define COBOTSENSE_HC_LINE_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

// Writes the line (no line ending) into `out`; its length, or 0 when it does not fit in `size`.
static inline size_t format_hc_line(char *out, size_t size, uint32_t seq, uint32_t t1_us, uint32_t t2_us) {
  int n = snprintf(out, size, "HC,%lu,%lu,%lu", (unsigned long)seq, (unsigned long)t1_us,
                   (unsigned long)t2_us);
  return (n > 0 && (size_t)n < size) ? (size_t)n : 0;
}

#endif
