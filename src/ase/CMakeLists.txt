asekit_module(asekit_ase
  SOURCES parser.cpp
  DEPS asekit_core)
