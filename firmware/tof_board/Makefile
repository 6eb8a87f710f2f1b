# The TOF board sketch for an Arduino Uno: `make` -> build-uno/*.hex; `make upload
# MONITOR_PORT=/dev/ttyACM0` flashes it.
include ../uno.mk
