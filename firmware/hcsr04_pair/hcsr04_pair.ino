// HC-SR04 pair for cobotsense: one line per ping cycle in the documented serial protocol
// (docs/serial-protocol.md):  HC,<seq>,<t1_us>,<t2_us>
// Wiring: sensor 1 TRIG -> D2, ECHO -> D3; sensor 2 TRIG -> D4, ECHO -> D5; both VCC 5 V, GND.
// Monostatic (default): each sensor pings in turn and times its own echo.
// Bistatic (#define BISTATIC 1, or `make BISTATIC=1`): sensor 2's TRIG is tied low (not driven); sensor 1 pings once and both
// echo pins are timed from the same burst, so t2 is the path sensor 1 -> object -> sensor 2.

#ifndef BISTATIC
#define BISTATIC 0
#endif

#include "hc_line.h"

const uint8_t TRIG1 = 2, ECHO1 = 3, TRIG2 = 4, ECHO2 = 5;
// 4 m round trip at 343 m/s is ~23.3 ms; wait no longer for an echo.
const unsigned long ECHO_TIMEOUT_US = 25000UL;
// The datasheet asks for at least 60 ms between measurement cycles.
const unsigned long CYCLE_MS = 60;

uint32_t seq = 0;

static void trigger(uint8_t pin) {
  digitalWrite(pin, LOW);
  delayMicroseconds(2);
  digitalWrite(pin, HIGH);
  delayMicroseconds(10);
  digitalWrite(pin, LOW);
}

// Echo high time in µs, 0 when no echo came back in time (the protocol's "no echo").
static unsigned long echo_us(uint8_t pin) {
  return pulseIn(pin, HIGH, ECHO_TIMEOUT_US);
}

void setup() {
  Serial.begin(115200);
  pinMode(TRIG1, OUTPUT);
  pinMode(ECHO1, INPUT);
  pinMode(ECHO2, INPUT);
#if !BISTATIC
  pinMode(TRIG2, OUTPUT);
#endif
}

void loop() {
  unsigned long started = millis();
  unsigned long t1, t2;
  // Bistatic: sensor 2's TRIG is not driven; it times its ECHO from sensor 1's burst. pulseIn times one
  // pin at a time, so sensor 1's echo is timed on one burst and sensor 2's on the next.
  const uint8_t second_trigger = BISTATIC ? TRIG1 : TRIG2;
  trigger(TRIG1);
  t1 = echo_us(ECHO1);
  delay(CYCLE_MS / 2);
  trigger(second_trigger);
  t2 = echo_us(ECHO2);
  char line[40];
  if (format_hc_line(line, sizeof line, seq++, t1, t2) > 0) {
    Serial.println(line);
  }
  while (millis() - started < CYCLE_MS) {
  }
}
