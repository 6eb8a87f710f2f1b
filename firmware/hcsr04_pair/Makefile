# The HC-SR04 pair sketch for an Arduino Uno: `make` -> build-uno/*.hex; `make BISTATIC=1` builds the
# bistatic wiring (sensor 2 only listens to sensor 1's burst) into build-uno-bistatic; `make upload
# MONITOR_PORT=/dev/ttyUSB0` flashes it.
ifeq ($(BISTATIC),1)
  CPPFLAGS += -DBISTATIC=1
  OBJDIR = build-uno-bistatic
endif
include ../uno.mk
