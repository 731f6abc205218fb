asekit_test(test_core SOURCES test_diagnostics.cpp test_text.cpp test_axes.cpp test_file.cpp test_math.cpp DEPS asekit_core)
