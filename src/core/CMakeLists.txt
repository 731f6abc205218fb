asekit_module(asekit_core
  SOURCES diagnostics.cpp file.cpp text.cpp axes.cpp math.cpp path.cpp
  DEPS glm::glm)
