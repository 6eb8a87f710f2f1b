# What both sketches' Makefiles share: an Arduino Uno with Debian's arduino-mk (apt: arduino-mk
# arduino-core-avr gcc-avr avr-libc). Each Makefile sets its own options, then includes this.
BOARD_TAG = uno
ARDUINO_DIR ?= /usr/share/arduino
# No sketchbook libraries: the sketches need only the core.
ARDUINO_SKETCHBOOK = $(CURDIR)
# arduino-mk reads the compiler version wrongly from Debian's avr-gcc and then compiles the core in
# C++98, where WString.cpp does not build: the standard the Arduino IDE uses.
CFLAGS_STD = -std=gnu11 -flto -fno-fat-lto-objects
CXXFLAGS_STD = -std=gnu++11 -fno-threadsafe-statics -flto
# Debian's avr-gcc 5.4 defines DECIMAL_DIG (float.h) for C99 only, and Debian's core 1.8.7 uses it from
# C++ (WString.cpp): give it the compiler's own value.
CPPFLAGS += -DDECIMAL_DIG=__DECIMAL_DIG__
include $(ARDUINO_DIR)/Arduino.mk
