# tests/lib/actuators
