// 3-emitter / 3-receiver ultrasonic TOF board for cobotsense (seed 003): fires E1, E2, E3 in turn and
// times the first rising edge of each receiver's conditioned (comparator) output, then prints one line in
// the documented serial protocol (docs/serial-protocol.md):
//   TOF,<seq>,<t11>,<t12>,<t13>,<t21>,...,<t33>
// times in µs with two decimals, raw (the bridge subtracts the configured dead times), 0 = no edge seen.
// Arduino Uno (16 MHz). Emitters (via drivers) on D2, D3, D4; receivers' digital outputs on D8, D9, D10
// (PORTB 0..2, pin-change interrupt PCINT0..2). Timer1 runs free at 16 MHz: 1 tick = 62.5 ns.
// The test suite compiles it for an Uno with Debian's arduino-mk (scripts/firmware.sh) and checks the
// line formatting (tof_line.h) on the host.

#include "tof_line.h"

const uint8_t EMITTER_PINS[3] = {2, 3, 4};
const uint8_t RECEIVER_MASK = 0b00000111;       // PB0..PB2 = D8..D10
const uint8_t BURST_PERIODS = 8;                // 8 cycles of 40 kHz
const uint16_t LISTEN_TICKS = 48000;            // 3 ms: 1 m of flight, beyond the board's 70 cm range
const unsigned long FRAME_US = 16667;           // 60 Hz

volatile uint16_t start_tick;
volatile uint16_t edge_tick[3];
volatile uint8_t seen;

ISR(PCINT0_vect) {
  uint16_t now = TCNT1;
  uint8_t rising = PINB & RECEIVER_MASK & ~seen;
  for (uint8_t j = 0; j < 3; j++) {
    if (rising & (1 << j)) {
      edge_tick[j] = now - start_tick;
    }
  }
  seen |= rising;
}

// 40 kHz square burst on one emitter pin: 12.5 µs high, 12.5 µs low.
static void burst(uint8_t pin) {
  for (uint8_t k = 0; k < BURST_PERIODS; k++) {
    digitalWrite(pin, HIGH);
    delayMicroseconds(12);
    digitalWrite(pin, LOW);
    delayMicroseconds(12);
  }
}

void setup() {
  Serial.begin(115200);
  for (uint8_t i = 0; i < 3; i++) {
    pinMode(EMITTER_PINS[i], OUTPUT);
  }
  DDRB &= ~RECEIVER_MASK;
  TCCR1A = 0;
  TCCR1B = _BV(CS10);  // no prescaler
  PCMSK0 = RECEIVER_MASK;
  PCICR |= _BV(PCIE0);
}

uint32_t seq = 0;
uint16_t ticks[9];

void loop() {
  unsigned long frame_start = micros();
  for (uint8_t i = 0; i < 3; i++) {
    noInterrupts();
    seen = 0;
    start_tick = TCNT1;
    interrupts();
    burst(EMITTER_PINS[i]);
    while ((uint16_t)(TCNT1 - start_tick) < LISTEN_TICKS && seen != RECEIVER_MASK) {
    }
    for (uint8_t j = 0; j < 3; j++) {
      ticks[i * 3 + j] = (seen & (1 << j)) ? edge_tick[j] : 0;
    }
  }
  char line[96];
  if (format_tof_line(line, sizeof line, seq++, ticks) > 0) {
    Serial.println(line);
  }
  while (micros() - frame_start < FRAME_US) {
  }
}
